// The theme button and the system preference: applies the palette to the page and the canvas.

import { DARK, LIGHT } from '../render/draw';
import type { Renderer } from '../render/renderer';
import { $ } from './dom';
import { THEME_KEY, type Theme, initialTheme, otherTheme, saveTheme } from './theme';

function storage(): Storage | undefined {
  try {
    return window.localStorage;
  } catch {
    return undefined;
  }
}

export class ThemeControl {
  theme: Theme = 'light';

  constructor(private readonly renderer: Renderer) {
    const media = window.matchMedia?.('(prefers-color-scheme: dark)');
    this.apply(initialTheme(storage(), media?.matches ?? false));
    media?.addEventListener('change', (e) => {
      // Follow the system only while the user has not chosen.
      if (storage()?.getItem(THEME_KEY) == null) this.apply(e.matches ? 'dark' : 'light');
    });
    $('theme').addEventListener('click', () => this.toggle());
  }

  get palette(): typeof DARK {
    return this.theme === 'dark' ? DARK : LIGHT;
  }

  private apply(t: Theme): void {
    this.theme = t;
    document.documentElement.dataset['theme'] = t;
    this.renderer.setPalette(this.palette);
    $('theme').setAttribute('aria-pressed', String(t === 'dark'));
  }

  toggle(): void {
    const t = otherTheme(this.theme);
    saveTheme(storage(), t);
    this.apply(t);
  }
}
