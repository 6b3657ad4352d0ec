// Keyboard shortcuts: one table drives both the key handling and the help overlay, so the
// overlay cannot drift from what the keys do. Pure, unit-tested.

export type Action =
  | 'help'
  | 'close'
  | 'fit'
  | 'run'
  | 'step'
  | 'stop'
  | 'zoom-in'
  | 'zoom-out'
  | 'pan-left'
  | 'pan-right'
  | 'pan-up'
  | 'pan-down'
  | 'layer-triangles'
  | 'layer-obtuse'
  | 'layer-steiner'
  | 'layer-points'
  | 'layer-constraints'
  | 'layer-boundary'
  | 'theme'
  | 'svg'
  | 'download'
  | 'improve'
  | 'open';

export interface Shortcut {
  /** KeyboardEvent.key values that trigger it */
  keys: string[];
  /** how the help shows the keys */
  label: string;
  action: Action;
  description: string;
}

export const SHORTCUTS: readonly Shortcut[] = [
  { keys: ['?'], label: '?', action: 'help', description: 'show or hide this help' },
  { keys: ['Escape'], label: 'Esc', action: 'close', description: 'close the help' },
  { keys: ['o'], label: 'o', action: 'open', description: 'open files…' },
  { keys: [' '], label: 'Space', action: 'run', description: 'start, pause or resume the search' },
  { keys: ['s'], label: 's', action: 'step', description: 'one move (starts paused if idle)' },
  { keys: ['x'], label: 'x', action: 'stop', description: 'stop and keep the best solution' },
  { keys: ['i'], label: 'i', action: 'improve', description: 'improve the shown verified solution (warm start)' },
  { keys: ['f', '0'], label: 'f / 0', action: 'fit', description: 'fit the drawing to the view' },
  { keys: ['+', '='], label: '+', action: 'zoom-in', description: 'zoom in' },
  { keys: ['-', '_'], label: '−', action: 'zoom-out', description: 'zoom out' },
  { keys: ['ArrowLeft'], label: '←', action: 'pan-left', description: 'pan left' },
  { keys: ['ArrowRight'], label: '→', action: 'pan-right', description: 'pan right' },
  { keys: ['ArrowUp'], label: '↑', action: 'pan-up', description: 'pan up' },
  { keys: ['ArrowDown'], label: '↓', action: 'pan-down', description: 'pan down' },
  { keys: ['1'], label: '1', action: 'layer-triangles', description: 'layer: triangle edges' },
  { keys: ['2'], label: '2', action: 'layer-obtuse', description: 'layer: obtuse triangles' },
  { keys: ['3'], label: '3', action: 'layer-steiner', description: 'layer: Steiner points' },
  { keys: ['4'], label: '4', action: 'layer-points', description: 'layer: input points' },
  { keys: ['5'], label: '5', action: 'layer-constraints', description: 'layer: constraints' },
  { keys: ['6'], label: '6', action: 'layer-boundary', description: 'layer: boundary' },
  { keys: ['d'], label: 'd', action: 'theme', description: 'dark / light theme' },
  { keys: ['e'], label: 'e', action: 'svg', description: 'export the view as SVG' },
  { keys: ['w'], label: 'w', action: 'download', description: 'download the verified solution' },
];

export interface KeyLike {
  key: string;
  ctrlKey?: boolean;
  metaKey?: boolean;
  altKey?: boolean;
  /** tag name of the focused element */
  targetTag?: string | undefined;
  /** `type` of a focused input element */
  targetType?: string | undefined;
}

/** Inputs that take no typed text: shortcuts still work while one has the focus. */
const NO_TEXT_INPUTS = new Set(['checkbox', 'radio', 'button', 'submit', 'reset', 'range', 'color', 'file']);

/** The action of a key press, or undefined (modifier chords and typing in fields are left alone). */
export function actionFor(e: KeyLike): Action | undefined {
  if (e.ctrlKey || e.metaKey || e.altKey) return undefined;
  const tag = (e.targetTag ?? '').toUpperCase();
  const textless = tag === 'INPUT' && NO_TEXT_INPUTS.has((e.targetType ?? '').toLowerCase());
  if ((tag === 'INPUT' && !textless) || tag === 'SELECT' || tag === 'TEXTAREA') {
    return e.key === 'Escape' ? 'close' : undefined;
  }
  // Space on a focused button or checkbox activates it; leave it to the browser.
  if (e.key === ' ' && (tag === 'BUTTON' || textless)) return undefined;
  const hit = SHORTCUTS.find((s) => s.keys.includes(e.key));
  return hit?.action;
}
