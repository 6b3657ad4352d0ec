// SVG export of the current view: the same layers, palette and camera as the canvas, in CSS
// pixels, with one <path> per layer (a few thousand triangles stay a small file). Pure.

import { forEachEdgeOnce } from './edges';
import { type Layers, type Palette, type Scene, type View, dotRadius, toScreenX, toScreenY } from './draw';

const f = (v: number): string => (Math.round(v * 100) / 100).toString();

export function sceneToSvg(scene: Scene, view: View, layers: Layers, colors: Palette, title = ''): string {
  const W = Math.round(view.width);
  const H = Math.round(view.height);
  const X = (x: number): string => f(toScreenX(view, x));
  const Y = (y: number): string => f(toScreenY(view, y));
  const out: string[] = [];
  out.push(
    `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" viewBox="0 0 ${W} ${H}">`,
    `<title>${escapeXml(title)}</title>`,
    `<rect width="100%" height="100%" fill="${colors.background}"/>`,
  );
  const mesh = scene.mesh;
  const pos = mesh ? mesh.positions : scene.points;
  const pt = (i: number): string => `${X(pos[2 * i] as number)} ${Y(pos[2 * i + 1] as number)}`;
  const ok = (i: number): boolean => Number.isFinite(pos[2 * i] as number) && Number.isFinite(pos[2 * i + 1] as number);
  if (mesh) {
    const tri = mesh.triangles;
    if (layers.obtuse) {
      const d: string[] = [];
      if (tri && mesh.obtuse) {
        for (let t = 0; 3 * t + 2 < tri.length; t++) {
          if ((mesh.obtuse[t] ?? 0) > 0) d.push(`M${pt(tri[3 * t] as number)}L${pt(tri[3 * t + 1] as number)}L${pt(tri[3 * t + 2] as number)}Z`);
        }
      } else if (mesh.obtuseTriangles) {
        const o = mesh.obtuseTriangles;
        for (let i = 0; i + 2 < o.length; i += 3) d.push(`M${pt(o[i] as number)}L${pt(o[i + 1] as number)}L${pt(o[i + 2] as number)}Z`);
      }
      if (d.length) {
        out.push(`<path class="obtuse" d="${d.join('')}" fill="${colors.obtuse}" stroke="${colors.obtuseStroke}" stroke-width="0.8"/>`);
      }
    }
    if (layers.triangles) {
      const d: string[] = [];
      if (tri && !mesh.edges) forEachEdgeOnce(tri, mesh.constrained, (a, b) => ok(a) && ok(b) && d.push(`M${pt(a)}L${pt(b)}`));
      if (mesh.edges) {
        const e = mesh.edges;
        for (let i = 0; i + 1 < e.length; i += 2) d.push(`M${pt(e[i] as number)}L${pt(e[i + 1] as number)}`);
      }
      if (d.length) {
        out.push(`<path class="edges" d="${d.join('')}" fill="none" stroke="${colors.edge}" stroke-width="0.8" stroke-linecap="round"/>`);
      }
    }
  }
  const ip = scene.points;
  const ipt = (i: number): string => `${X(ip[2 * i] as number)} ${Y(ip[2 * i + 1] as number)}`;
  if (layers.constraints && scene.constraints.length > 0) {
    const c = scene.constraints;
    const d: string[] = [];
    for (let i = 0; i + 1 < c.length; i += 2) d.push(`M${ipt(c[i] as number)}L${ipt(c[i + 1] as number)}`);
    out.push(`<path class="constraints" d="${d.join('')}" fill="none" stroke="${colors.constraint}" stroke-width="2.2" stroke-linecap="round"/>`);
  }
  if (layers.boundary && scene.boundary.length > 0) {
    const pts = [...scene.boundary].map((v) => ipt(v).replace(' ', ',')).join(' ');
    out.push(`<polygon class="boundary" points="${pts}" fill="none" stroke="${colors.boundary}" stroke-width="2.6" stroke-linejoin="round"/>`);
  }
  const n = pos.length / 2;
  const numInput = mesh ? mesh.numInput : n;
  const r = f(dotRadius(n));
  const dots = (from: number, to: number, cls: string, color: string): void => {
    const items: string[] = [];
    for (let v = from; v < to; v++) if (ok(v)) items.push(`<circle cx="${X(pos[2 * v] as number)}" cy="${Y(pos[2 * v + 1] as number)}" r="${r}"/>`);
    if (items.length) out.push(`<g class="${cls}" fill="${color}">${items.join('')}</g>`);
  };
  if (layers.steiner && mesh) dots(numInput, n, 'steiner', colors.steiner);
  if (layers.points) dots(0, Math.min(numInput, n), 'input', colors.input);
  const cmp = scene.compare;
  if (cmp) {
    // The compared solution, as on the canvas: dashed edges, square Steiner points.
    const cp = cmp.positions;
    const cpt = (i: number): string => `${X(cp[2 * i] as number)} ${Y(cp[2 * i + 1] as number)}`;
    const d: string[] = [];
    for (let i = 0; i + 1 < cmp.edges.length; i += 2) d.push(`M${cpt(cmp.edges[i] as number)}L${cpt(cmp.edges[i + 1] as number)}`);
    if (d.length) out.push(`<path class="compare" d="${d.join('')}" fill="none" stroke="${colors.compare}" stroke-width="1.2" stroke-dasharray="5 4"/>`);
    const h = dotRadius(n) + 2.5;
    const sq: string[] = [];
    for (let v = cmp.numInput; 2 * v + 1 < cp.length; v++) {
      sq.push(`<rect x="${f(toScreenX(view, cp[2 * v] as number) - h)}" y="${f(toScreenY(view, cp[2 * v + 1] as number) - h)}" width="${f(2 * h)}" height="${f(2 * h)}"/>`);
    }
    if (sq.length) out.push(`<g class="compare-steiner" fill="none" stroke="${colors.compare}" stroke-width="1.6">${sq.join('')}</g>`);
  }
  out.push('</svg>');
  return out.join('\n');
}

function escapeXml(s: string): string {
  return s.replace(/[<>&"']/g, (c) => ({ '<': '&lt;', '>': '&gt;', '&': '&amp;', '"': '&quot;', "'": '&apos;' })[c] ?? c);
}
