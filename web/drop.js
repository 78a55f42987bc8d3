// Files in: drag and drop anywhere on the page, and the file picker. Calls onFiles([File, ...]) with every file
// dropped or picked (directories are skipped; the format is recognised from content by the engine, not here).
export function installFileInput({ overlay, input, onFiles }) {
  let depth = 0;
  const hasFiles = (e) => e.dataTransfer && [...(e.dataTransfer.types || [])].includes('Files');
  window.addEventListener('dragenter', (e) => {
    if (!hasFiles(e)) return;
    e.preventDefault();
    depth++;
    overlay.hidden = false;
  });
  window.addEventListener('dragover', (e) => {
    if (!hasFiles(e)) return;
    e.preventDefault();
    e.dataTransfer.dropEffect = 'copy';
  });
  window.addEventListener('dragleave', () => {
    depth = Math.max(0, depth - 1);
    if (depth === 0) overlay.hidden = true;
  });
  window.addEventListener('drop', (e) => {
    e.preventDefault();
    depth = 0;
    overlay.hidden = true;
    // A dropped folder arrives as an untyped 0-byte File; only its entry tells it from an empty file, which must
    // reach the engine and get its message ("the file is empty") instead of vanishing.
    const items = [...(e.dataTransfer?.items || [])].filter((it) => it.kind === 'file');
    const files = items.length
      ? items.filter((it) => !(it.webkitGetAsEntry && it.webkitGetAsEntry()?.isDirectory)).map((it) => it.getAsFile()).filter(Boolean)
      : [...(e.dataTransfer?.files || [])];
    if (files.length) onFiles(files);
  });
  input.addEventListener('change', () => {
    const files = [...input.files];
    input.value = '';
    if (files.length) onFiles(files);
  });
}
