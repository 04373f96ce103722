// The "BVH info" panel: a textarea whose content is parsed on every edit with s2m.bvhInfo().

/** Formats bvhInfo()'s result for the page. */
export function describeBvhInfo(info) {
  if (!info.ok) return `error: ${info.error}`;
  return `${info.joints} joints, ${info.frames} frames at ${info.fps} fps`;
}

export function mountBvhPanel(panel, s2m) {
  const input = panel.querySelector('#bvh-input');
  const output = panel.querySelector('#bvh-info');
  const update = () => {
    if (input.value.trim() === '') {
      output.textContent = '';
      delete output.dataset.ok;
      return;
    }
    const info = s2m.bvhInfo(input.value);
    output.textContent = describeBvhInfo(info);
    output.dataset.ok = String(info.ok);
  };
  input.addEventListener('input', update);
  update();
}
