// The page side of io/load.worker.ts: classify files in a worker, or here if no worker can start.

import { type Source, fileSource, loadSources } from './load';
import type { Classified } from './schema';

export class Loader {
  private worker: Worker | undefined;
  private next = 1;
  private readonly waiting = new Map<number, (c: Classified[]) => void>();

  private start(): Worker | undefined {
    if (this.worker) return this.worker;
    try {
      const w = new Worker(new URL('./load.worker.ts', import.meta.url), { type: 'module', name: 'load' });
      w.onmessage = (ev: MessageEvent<{ id: number; classified: Classified[] }>) => {
        const done = this.waiting.get(ev.data.id);
        this.waiting.delete(ev.data.id);
        done?.(ev.data.classified);
      };
      w.onerror = () => {
        // Whatever was waiting is lost with the worker: answer with an error each, start anew later.
        for (const done of this.waiting.values()) done([{ kind: 'error', name: 'files', message: 'the file reader worker failed; drop the files again' }]);
        this.waiting.clear();
        this.worker?.terminate();
        this.worker = undefined;
      };
      this.worker = w;
      return w;
    } catch {
      return undefined;
    }
  }

  files(files: File[]): Promise<Classified[]> {
    const w = this.start();
    if (!w) return loadSources(files.map(fileSource));
    const id = this.next++;
    return new Promise((res) => {
      this.waiting.set(id, res);
      w.postMessage({ id, files });
    });
  }

  /** Sources that are not files (bundled examples): small, read here. */
  sources(sources: Source[]): Promise<Classified[]> {
    return loadSources(sources);
  }
}
