// Files out: a save through an object URL (no network), and zipFiles, which bundles several results into one .zip
// (fflate). The names and formats come from the engine (the 'exported' reply's suggestedName).
import { zipSync } from 'fflate';

export function saveBytes(bytes, name, type = 'application/octet-stream') {
  const url = URL.createObjectURL(new Blob([bytes], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.rel = 'noopener';
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

// entries: [{name, bytes: Uint8Array}] → one zip archive (names made unique).
export function zipFiles(entries) {
  const files = {};
  for (const { name, bytes } of entries) {
    let n = name, k = 2;
    while (files[n]) n = name.replace(/(\.[^.]+)$/, `-${k++}$1`);
    files[n] = [bytes, { level: 6 }];
  }
  return zipSync(files);
}
