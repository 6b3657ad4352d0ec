// The search and view controls: wires buttons, fields and layer boxes to commands, builds the
// key action table from the same commands, validates the options and enables what applies.
// Owns #start … #stop, #budget, #seed, #speed, #stop-best, #options-error, the layer boxes and
// the list / verification buttons.

import type { Renderer } from '../render/renderer';
import { type Item, downloadable, isActive } from '../state/items';
import { originLabel } from '../state/job';
import type { Shown } from '../state/scene';
import { solutionFileName } from '../io/names';
import { PACES } from '../worker/protocol';
import { $, button, el, input, setText } from './dom';
import type { LogKind } from './host';
import type { ActionTable } from './keys';
import { type SearchOptions, parseOptions } from './options';

/** Layer checkboxes and the renderer layer each one drives. */
export const LAYER_BOXES = [
  ['l-tri', 'triangles'],
  ['l-obtuse', 'obtuse'],
  ['l-steiner', 'steiner'],
  ['l-points', 'points'],
  ['l-constraints', 'constraints'],
  ['l-boundary', 'boundary'],
] as const;
export type LayerKey = (typeof LAYER_BOXES)[number][1];

/** What the controls can ask the app to do. */
export interface Commands {
  start(): void;
  run(): void;
  pause(): void;
  resume(): void;
  step(): void;
  stop(): void;
  improve(): void;
  solveAll(): void;
  stopAll(): void;
  removeAll(): void;
  toggleOther(): void;
  toggleCompare(): void;
  downloadKept(): void;
  downloadOther(): void;
  downloadZip(): void;
  exportSvg(): void;
  forgetStored(): void;
  setPace(index: number): void;
  toggleTheme(): void;
  toggleHelp(show?: boolean): void;
}

export const DEFAULT_PACE = 3;

export function installControls(c: Commands, renderer: Renderer): void {
  const speed = $('speed') as HTMLSelectElement;
  PACES.forEach((p, i) => {
    const o = el('option', undefined, p.label);
    o.value = String(i);
    speed.append(o);
  });
  speed.value = String(DEFAULT_PACE);
  speed.addEventListener('change', () => c.setPace(Number(speed.value)));
  const on = (id: string, f: () => void): void => $(id).addEventListener('click', f);
  on('start', () => c.start());
  on('pause', () => c.pause());
  on('resume', () => c.resume());
  on('step', () => c.step());
  on('stop', () => c.stop());
  on('solve-all', () => c.solveAll());
  on('stop-all', () => c.stopAll());
  on('remove-all', () => c.removeAll());
  on('download', () => c.downloadKept());
  on('download-other', () => c.downloadOther());
  on('show-other', () => c.toggleOther());
  on('compare', () => c.toggleCompare());
  on('improve', () => c.improve());
  on('svg', () => c.exportSvg());
  on('download-all', () => c.downloadZip());
  on('fit', () => renderer.fit());
  on('clear-messages', () => {
    $('messages').textContent = '';
  });
  on('clear-store', () => c.forgetStored());
  for (const [id, key] of LAYER_BOXES) {
    const box = input(id);
    box.addEventListener('change', () => renderer.setLayer(key, box.checked));
  }
}

function toggleLayer(renderer: Renderer, key: LayerKey): void {
  const entry = LAYER_BOXES.find((l) => l[1] === key);
  if (!entry) return;
  const box = input(entry[0]);
  box.checked = !box.checked;
  renderer.setLayer(key, box.checked);
}

/** Every shortcut action, as a command (no DOM clicks). */
export function actionTable(c: Commands, renderer: Renderer): ActionTable {
  const pan = 80;
  const layer = (k: LayerKey) => () => toggleLayer(renderer, k);
  return {
    help: () => c.toggleHelp(),
    close: () => c.toggleHelp(false),
    open: () => input('file-input').click(),
    fit: () => renderer.fit(),
    run: () => c.run(),
    step: () => c.step(),
    stop: () => c.stop(),
    improve: () => c.improve(),
    'zoom-in': () => renderer.zoom(1.25),
    'zoom-out': () => renderer.zoom(0.8),
    'pan-left': () => renderer.pan(pan, 0),
    'pan-right': () => renderer.pan(-pan, 0),
    'pan-up': () => renderer.pan(0, pan),
    'pan-down': () => renderer.pan(0, -pan),
    'layer-triangles': layer('triangles'),
    'layer-obtuse': layer('obtuse'),
    'layer-steiner': layer('steiner'),
    'layer-points': layer('points'),
    'layer-constraints': layer('constraints'),
    'layer-boundary': layer('boundary'),
    theme: () => c.toggleTheme(),
    svg: () => c.exportSvg(),
    download: () => c.downloadKept(),
  };
}

/** The typed options, or undefined after saying (next to the fields and in the log) what is wrong. */
export function readOptions(log: (kind: LogKind, file: string | undefined, text: string) => void): SearchOptions | undefined {
  const parsed = parseOptions(input('budget').value, input('seed').value);
  const box = $('options-error');
  input('budget').setAttribute('aria-invalid', String(!parsed.ok && parsed.errors.some((e) => e.startsWith('budget'))));
  input('seed').setAttribute('aria-invalid', String(!parsed.ok && parsed.errors.some((e) => e.startsWith('seed'))));
  if (!parsed.ok) {
    box.hidden = false;
    setText(box, `Not started: ${parsed.errors.join('; ')}.`);
    for (const e of parsed.errors) log('error', undefined, `not started: ${e}`);
    return undefined;
  }
  box.hidden = true;
  return parsed.options;
}

export function stopAtBest(): boolean {
  return input('stop-best').checked;
}

/** Enables exactly the buttons that apply to the selection and the list. */
export function refreshButtons(items: readonly Item[], it: Item | undefined, shown: Shown | undefined): void {
  const s = it?.status;
  const active = it ? isActive(it) : false;
  button('start').disabled = !it || active;
  button('pause').disabled = s !== 'running';
  button('resume').disabled = s !== 'paused';
  button('step').disabled = !it || s === 'running' || s === 'queued';
  button('stop').disabled = !active;
  button('solve-all').disabled = !items.some((x) => !isActive(x) && x.status !== 'verified');
  button('stop-all').disabled = !items.some(isActive);
  button('remove-all').disabled = items.length === 0;
  const kept = it ? downloadable(it) : undefined;
  button('download').disabled = !kept;
  button('download').title =
    it && kept ? `download the kept solution (${originLabel(kept)}) as ${solutionFileName(it.uid)} (w)` : 'nothing verified to download yet';
  button('improve').disabled = !it || active || shown?.kind !== 'solution' || !shown.cand.verified.report.valid;
  button('svg').disabled = !it;
  button('compare').disabled = !it?.kept || !it.other;
  button('download-all').disabled = !items.some((x) => downloadable(x));
  setText(button('start'), it && it.runs > 0 && !active ? 'Restart' : 'Start');
}
