/// <reference lib="webworker" />
// Render worker: owns the canvas (transferred with transferControlToOffscreen) and draws every
// frame, so rasterising thousands of triangles never blocks the page's main thread. The page
// sends the scene, the camera, layers, palette and the hovered triangle; frames are coalesced
// to one per animation frame, and large meshes are drawn at most LARGE_MESH_FPS times a second
// (the solver shares the cores with this worker).

import { type RenderReply, type RenderRequest, LARGE_MESH_FPS, LARGE_MESH_TRIANGLES } from './messages';
import {
  ALL_LAYERS,
  type Highlight,
  LIGHT,
  type Layers,
  type Palette,
  type Scene,
  ScreenBuffer,
  type View,
  drawScene,
} from './draw';

declare const self: DedicatedWorkerGlobalScope;

let canvas: OffscreenCanvas | undefined;
let ctx: OffscreenCanvasRenderingContext2D | undefined;
let view: View = { cx: 0, cy: 0, scale: 1, width: 1, height: 1, dpr: 1 };
let scene: Scene | undefined;
let layers: Layers = { ...ALL_LAYERS };
let colors: Palette = LIGHT;
let highlight: Highlight;
const buf = new ScreenBuffer();
let pending = false;
let capTimer: ReturnType<typeof setTimeout> | undefined;
let lastDraw = -Infinity;
let frames = 0;

function post(r: RenderReply): void {
  self.postMessage(r);
}

const raf: (cb: () => void) => void =
  typeof self.requestAnimationFrame === 'function'
    ? (cb) => {
        self.requestAnimationFrame(() => cb());
      }
    : (cb) => {
        setTimeout(cb, 16);
      };

function request(capped: boolean): void {
  if (pending) return;
  if (capped) {
    if (capTimer !== undefined) return;
    const wait = lastDraw + 1000 / LARGE_MESH_FPS - performance.now();
    if (wait > 0) {
      capTimer = setTimeout(() => {
        capTimer = undefined;
        request(false);
      }, wait);
      return;
    }
  }
  pending = true;
  raf(() => {
    pending = false;
    draw();
  });
}

function draw(): void {
  if (!canvas || !ctx) return;
  lastDraw = performance.now();
  const w = Math.max(1, Math.round(view.width * view.dpr));
  const h = Math.max(1, Math.round(view.height * view.dpr));
  if (canvas.width !== w || canvas.height !== h) {
    canvas.width = w;
    canvas.height = h;
  }
  try {
    drawScene(ctx, view, scene, layers, colors, buf, highlight);
    frames++;
    post({ type: 'drawn', frames });
  } catch (err) {
    post({ type: 'error', message: err instanceof Error ? err.message : String(err) });
  }
}

self.onmessage = (ev: MessageEvent<RenderRequest>): void => {
  const m = ev.data;
  switch (m.type) {
    case 'init': {
      canvas = m.canvas;
      const c = canvas.getContext('2d', { alpha: false });
      if (!c) {
        post({ type: 'error', message: '2D context is not available on the OffscreenCanvas' });
        return;
      }
      ctx = c;
      view = m.view;
      request(false);
      return;
    }
    case 'scene': {
      scene = m.scene;
      const triangles = (scene?.mesh?.triangles?.length ?? 0) / 3;
      request(!m.immediate && triangles > LARGE_MESH_TRIANGLES);
      return;
    }
    case 'view':
      view = m.view;
      request(false);
      return;
    case 'layers':
      layers = m.layers;
      request(false);
      return;
    case 'palette':
      colors = m.palette;
      request(false);
      return;
    case 'highlight':
      highlight = m.highlight;
      request(false);
      return;
  }
};
