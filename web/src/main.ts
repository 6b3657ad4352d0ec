// Bootstrap only: build the app once the DOM is there, and report anything unexpected.
import { App } from './app';
import { initNames } from './io/names';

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

// The file-name rule lives in the wasm module (io/names.ts); load it before the app starts.
function boot(): void {
  initNames().then(start, (err: unknown) => {
    const msg = document.createElement('p');
    msg.textContent = `The app could not load its WebAssembly module: ${err instanceof Error ? err.message : String(err)}`;
    document.body.prepend(msg);
  });
}

if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', boot);
else boot();
