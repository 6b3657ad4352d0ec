// Messages between the page and the render worker (render.worker.ts).

import type { Highlight, Layers, Palette, Scene, View } from './draw';

export type RenderRequest =
  | { type: 'init'; canvas: OffscreenCanvas; view: View }
  /** `immediate`: draw at the next frame even for a large mesh (user action, not animation) */
  | { type: 'scene'; scene: Scene | undefined; immediate: boolean }
  | { type: 'view'; view: View }
  | { type: 'layers'; layers: Layers }
  | { type: 'palette'; palette: Palette }
  | { type: 'highlight'; highlight: Highlight };

/** `ms`: how long the frame took to draw (benchmarks read it from the canvas's data-draw-ms). */
export type RenderReply = { type: 'drawn'; frames: number; ms: number } | { type: 'error'; message: string };

/** Above this many triangles, new scenes (solver snapshots) are drawn at most LARGE_MESH_FPS times a second. */
export const LARGE_MESH_TRIANGLES = 2000;
export const LARGE_MESH_FPS = 12;
