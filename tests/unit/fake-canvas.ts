// A recording stand-in for Path2D and the 2D context (node has neither), for the drawing tests.

export class FakePath {
  segments = 0;
  arcs = 0;
  closes = 0;
  moveTo(): void {}
  lineTo(): void {
    this.segments++;
  }
  arc(): void {
    this.arcs++;
  }
  closePath(): void {
    this.closes++;
  }
  rect(): void {
    this.segments += 4;
  }
}

export interface Op {
  op: string;
  style?: string;
  path?: FakePath;
  args?: number[];
}

export function fakeCtx(): { ctx: CanvasRenderingContext2D; ops: Op[] } {
  const ops: Op[] = [];
  const state: Record<string, unknown> = {};
  const ctx = {
    setTransform: (...args: number[]) => ops.push({ op: 'setTransform', args }),
    fillRect: (...args: number[]) => ops.push({ op: 'fillRect', style: state['fillStyle'] as string, args }),
    fill: (p?: FakePath) => ops.push({ op: 'fill', style: state['fillStyle'] as string, ...(p ? { path: p } : {}) }),
    stroke: (p?: FakePath) => ops.push({ op: 'stroke', style: state['strokeStyle'] as string, ...(p ? { path: p } : {}) }),
    drawImage: (..._args: unknown[]) => ops.push({ op: 'drawImage' }),
    beginPath: () => {},
    arc: () => {},
    moveTo: () => {},
    lineTo: () => {},
  };
  const proxy = new Proxy(ctx, {
    set(_t, key, value) {
      state[String(key)] = value;
      return true;
    },
  });
  return { ctx: proxy as unknown as CanvasRenderingContext2D, ops };
}

