// Bootstrap only: build the app once the DOM is there, and report anything unexpected.
import { App } from './app';

function start(): void {
  try {
    const app = new App();
    window.addEventListener('unhandledrejection', (e) => {
      app.log('error', undefined, `unexpected error: ${String(e.reason)}`);
    });
  } catch (err) {
    const msg = document.createElement('p');
    msg.textContent = `The app could not start: ${err instanceof Error ? err.message : String(err)}`;
    document.body.prepend(msg);
    throw err;
  }
}

if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
else start();
