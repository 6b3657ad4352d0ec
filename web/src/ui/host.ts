// What the page's parts may ask of the app (ui/app wiring implements it): the items, the
// selection, logging and storage. Parts never reach into each other directly.

import type { Item } from '../state/items';

export type LogKind = 'info' | 'warn' | 'error';

export interface Host {
  readonly items: readonly Item[];
  readonly selectedKey: number | undefined;
  item(key: number): Item | undefined;
  /** a new item (appended to the list) */
  add(item: Item): void;
  /** a changed item (replaces the one with its key, refreshes its row) */
  put(item: Item): void;
  select(key: number, refit: boolean): void;
  refresh(): void;
  log(kind: LogKind, file: string | undefined, text: string): void;
  /** store the item and its kept solution in this browser (`blob`: the instance text as a Blob,
   * when one was made off the main thread) */
  persist(item: Item, blob?: Blob): void;
  nextKey(): number;
}
