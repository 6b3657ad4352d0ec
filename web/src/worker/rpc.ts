// A promise-based RPC client for the stateless requests (parse, verify) on one worker, which
// is replaced when it crashes. Unit-tested in tests/unit/pool.test.ts.

import type { Reply, Request } from './protocol';
import type { WorkerFactory, WorkerLike } from './pool';

type Pending = { resolve: (r: Reply) => void; reject: (e: Error) => void };

type Unsent<R> = R extends unknown ? Omit<R, 'id'> : never;

/** Request/response over one worker (parse and verify). A crashed worker is replaced and its
 * pending requests fail with the crash message. */
export class WorkerRpc {
  private worker: WorkerLike;
  private nextId = 1;
  private readonly pending = new Map<number, Pending>();

  constructor(
    private readonly factory: WorkerFactory,
    private readonly onCrashed: (message: string) => void = () => {},
  ) {
    this.worker = this.spawn();
  }

  request(msg: Unsent<Extract<Request, { type: 'parse' | 'verify' }>>): Promise<Reply> {
    const id = this.nextId++;
    return new Promise<Reply>((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      this.worker.postMessage({ ...msg, id } as Request);
    });
  }

  dispose(): void {
    this.worker.terminate();
    for (const p of this.pending.values()) p.reject(new Error('worker disposed'));
    this.pending.clear();
  }

  private spawn(): WorkerLike {
    const w = this.factory();
    w.onmessage = (ev) => {
      const reply = ev.data;
      if (reply.type === 'ready') return;
      if (reply.type === 'fatal') {
        this.crash(w, reply.message);
        return;
      }
      const p = this.pending.get(reply.id);
      if (!p) return;
      this.pending.delete(reply.id);
      p.resolve(reply);
    };
    w.onerror = (ev) => this.crash(w, ev.message ?? 'worker error');
    return w;
  }

  private crash(w: WorkerLike, message: string): void {
    if (w !== this.worker) return;
    w.onmessage = null;
    w.onerror = null;
    w.terminate();
    const failed = [...this.pending.values()];
    this.pending.clear();
    this.worker = this.spawn();
    for (const p of failed) p.reject(new Error(message));
    this.onCrashed(message);
  }
}
