// Reads and classifies dropped files off the main thread (unzip, UTF-8 decode, JSON.parse), so a
// 100 MB file cannot freeze the page. Request: { id, files: File[] }; reply: { id, classified }.

import { type Source, fileSource, loadSources } from './load';

interface LoadRequest {
  id: number;
  files: File[];
}

self.onmessage = async (ev: MessageEvent<LoadRequest>) => {
  const { id, files } = ev.data;
  const sources: Source[] = files.map(fileSource);
  const classified = await loadSources(sources);
  // The stored copy of each instance is made here: a Blob of a 60 MB string took the page ~1 s.
  for (const c of classified) if (c.kind === 'instance') c.blob = new Blob([c.text], { type: 'application/json' });
  self.postMessage({ id, classified });
};
