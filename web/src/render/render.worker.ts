/// <reference lib="webworker" />
// Render worker: owns the canvas (transferred with transferControlToOffscreen) and draws every
// frame, so rasterising thousands of triangles never blocks the page's main thread. The page
// sends the scene, the camera, layers, palette and the hovered triangle; painter.ts coalesces
// frames, caps solver snapshots of large meshes and moves a cached frame while the camera moves.

import type { RenderReply, RenderRequest } from './messages';
import { Painter } from './painter';

declare const self: DedicatedWorkerGlobalScope;

let painter: Painter | undefined;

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

self.onmessage = (ev: MessageEvent<RenderRequest>): void => {
  const m = ev.data;
  if (m.type === 'init') {
    const ctx = m.canvas.getContext('2d', { alpha: false });
    if (!ctx) {
      post({ type: 'error', message: '2D context is not available on the OffscreenCanvas' });
      return;
    }
    painter = new Painter(
      { canvas: m.canvas, ctx },
      {
        raf,
        makeCache: (w, h) => {
          const canvas = new OffscreenCanvas(w, h);
          const c = canvas.getContext('2d', { alpha: false });
          return c ? { canvas, ctx: c } : undefined;
        },
        drawn: (frames, ms) => post({ type: 'drawn', frames, ms }),
        error: (message) => post({ type: 'error', message }),
      },
    );
    painter.setView(m.view);
    return;
  }
  if (!painter) return;
  switch (m.type) {
    case 'scene':
      painter.setScene(m.scene, m.immediate);
      return;
    case 'view':
      painter.setView(m.view);
      return;
    case 'layers':
      painter.setLayers(m.layers);
      return;
    case 'palette':
      painter.setPalette(m.palette);
      return;
    case 'highlight':
      painter.setHighlight(m.highlight);
      return;
  }
};
