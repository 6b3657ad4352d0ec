// Keys go through an action table: each shortcut action maps to a handler (no DOM clicks), so a
// key does exactly what its handler does, whatever state the buttons are in.

import { type Action, actionFor } from './shortcuts';

export type ActionTable = Record<Action, () => void>;

/** Runs the handler of `action`; while a modal is open only `help` and `close` act. */
export function dispatch(table: ActionTable, action: Action, modalOpen: boolean): boolean {
  if (modalOpen && action !== 'help' && action !== 'close') return false;
  table[action]();
  return true;
}

export function installKeys(table: ActionTable, modalOpen: () => boolean): void {
  document.addEventListener('keydown', (e) => {
    const t = e.target as HTMLElement | null;
    const action = actionFor({
      key: e.key,
      ctrlKey: e.ctrlKey,
      metaKey: e.metaKey,
      altKey: e.altKey,
      targetTag: t?.tagName,
      targetType: t instanceof HTMLInputElement ? t.type : undefined,
    });
    if (!action) return;
    if (dispatch(table, action, modalOpen())) e.preventDefault();
  });
}
