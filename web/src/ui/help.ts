// The keyboard help overlay, built from the same table that drives the keys (ui/shortcuts.ts).

import { $, el } from './dom';
import { SHORTCUTS } from './shortcuts';

export class Help {
  constructor() {
    const table = $('help-table');
    for (const s of SHORTCUTS) {
      const tr = el('tr');
      const k = el('td');
      k.append(el('kbd', undefined, s.label));
      tr.append(k, el('td', undefined, s.description));
      table.append(tr);
    }
    $('help').addEventListener('click', () => this.toggle());
    $('help-close').addEventListener('click', () => this.toggle(false));
    $('help-overlay').addEventListener('click', (e) => {
      if (e.target === $('help-overlay')) this.toggle(false);
    });
  }

  get open(): boolean {
    return !$('help-overlay').hidden;
  }

  toggle(show?: boolean): void {
    const o = $('help-overlay');
    const open = show ?? o.hidden;
    o.hidden = !open;
    if (open) $('help-close').focus();
  }
}
