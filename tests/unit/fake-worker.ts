// A stand-in for a solver Web Worker in the pool tests: it records what the pool sends, and a
// test answers with `reply`. Subclasses may answer some requests themselves (`answer`).
import type { WorkerLike } from '../../web/src/worker/pool';
import type { Reply, Request } from '../../web/src/worker/protocol';

export class FakeWorker implements WorkerLike {
  /** Every worker made since the test last cleared it, in order of creation. */
  static all: FakeWorker[] = [];
  sent: Request[] = [];
  terminated = false;
  onmessage: ((ev: { data: Reply }) => void) | null = null;
  onerror: ((ev: { message?: string }) => void) | null = null;
  constructor() {
    FakeWorker.all.push(this);
  }
  postMessage(msg: Request): void {
    this.sent.push(msg);
    this.answer(msg);
  }
  /** Answers a request at once, as the real worker answers stateless ones; none by default. */
  protected answer(_msg: Request): void {}
  terminate(): void {
    this.terminated = true;
  }
  reply(r: Reply): void {
    this.onmessage?.({ data: r });
  }
  /** The ids of the jobs this worker was asked to solve. */
  solving(): number[] {
    return this.sent.flatMap((m) => (m.type === 'solve' ? [m.id] : []));
  }
  /** The requests of one type this worker was sent. */
  of<T extends Request['type']>(type: T): Extract<Request, { type: T }>[] {
    return this.sent.filter((m): m is Extract<Request, { type: T }> => m.type === type);
  }
}

/** An empty snapshot, for replies whose drawing the test does not look at. */
export const emptySnapshot = () => ({
  positions: new Float64Array(),
  triangles: new Uint32Array(),
  obtuse: new Uint8Array(),
  constrainedEdges: new Uint32Array(),
  numInput: 0,
  changed: new Uint32Array(),
});
