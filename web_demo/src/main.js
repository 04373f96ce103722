// The demo page: installs window.s2m, then wires the page to it: the story and its settings, the 3D
// view (viewer.js), play/pause and the scrub slider, the actions' timeline, the downloads and the
// BVH panel. Once loaded it generates the default story, so the character moves right away.
import './style.css';
import { BLENDS, defaultSceneText, installApi } from './s2m.js';
import { mountBvhPanel } from './bvh-panel.js';
import { Viewer } from './viewer.js';
import { DEFAULT_STORY } from './default-story.js';

const $ = (id) => document.getElementById(id);
const s2m = installApi(window);
const status = $('status');
const setStatus = (text, state) => {
  status.textContent = text;
  status.dataset.state = state;
};

$('story').value = DEFAULT_STORY;
$('scene').value = defaultSceneText;
$('scene-reset').addEventListener('click', () => {
  $('scene').value = defaultSceneText;
});
// The scene text when the user changed it, else null (the module's built-in scene, the same one).
const sceneArg = () => {
  const t = $('scene').value;
  if (t.trim() === defaultSceneText.trim()) return null;
  return t;
};
const viewer = new Viewer($('view'));
s2m.attachView(viewer);
// window.s2m.setBlend(name) moves the page's blending setting.
s2m.onBlend((name) => {
  $('blend').value = name;
});
s2m.useSettings(() => {
  const url = $('llm-url').value.trim();
  return {
    blend: $('blend').value || 'inertial',
    seed: Math.max(0, Number($('seed').value) || 0),
    llm: url ? { url, model: $('llm-model').value.trim(), apiKey: $('llm-key').value } : null,
  };
});

// The timeline strip: one block per action, the current one highlighted; a click seeks.
let actionBlocks = [];
let actions = [];
let cursor = null;
function buildTimeline(result) {
  const tl = $('timeline');
  tl.textContent = '';
  actions = result.report.actions ?? [];
  const n = result.frameCount;
  actionBlocks = actions.map((a) => {
    const d = document.createElement('div');
    d.className = 'action' + (a.locomotion ? ' locomotion' : '');
    d.style.left = `${(100 * a.start_frame) / n}%`;
    d.style.width = `${(100 * (a.end_frame - a.start_frame)) / n}%`;
    d.textContent = a.location ? `${a.text} → ${a.location}` : a.text;
    d.title = `${d.textContent} [${a.start_frame}, ${a.end_frame})`;
    tl.appendChild(d);
    return d;
  });
  cursor = document.createElement('div');
  cursor.className = 'cursor';
  tl.appendChild(cursor);
}
$('timeline').addEventListener('click', (e) => {
  if (!viewer.motion) return;
  const r = e.currentTarget.getBoundingClientRect();
  viewer.seek(((e.clientX - r.left) / r.width) * viewer.frameCount);
});

let current = -1;
let currentSegment = -1;
viewer.onFrame((f) => {
  const n = viewer.frameCount;
  $('scrub').value = String(f);
  $('frame-label').textContent = `frame ${f} / ${n} (${(f / viewer.fps).toFixed(1)} s)`;
  if (cursor) cursor.style.left = `${(100 * f) / n}%`;
  const i = actions.findIndex((a) => f >= a.start_frame && f < a.end_frame);
  if (i !== current) {
    actionBlocks[current]?.classList.remove('current');
    actionBlocks[i]?.classList.add('current');
    current = i;
    const a = actions[i];
    $('current-action').textContent = a ? `now: ${a.text}${a.location ? ` (to the ${a.location})` : ''}` : '';
  }
  const segs = viewer.motion?.result.report.segments ?? [];
  if (!segs[currentSegment] || f < segs[currentSegment].start_frame || f >= segs[currentSegment].end_frame) {
    currentSegment = segs.findIndex((s) => f >= s.start_frame && f < s.end_frame);
    const s = segs[currentSegment];
    $('current-segment').textContent = !s
      ? ''
      : s.source === 'transition'
        ? `transition (${s.method ?? 'blend'}), frames ${s.start_frame}–${s.end_frame}`
        : `${s.source} ${s.clip ?? ''}${s.clip_frame !== undefined ? ` from frame ${s.clip_frame}` : ''}` +
          `${s.similarity !== undefined ? `, text similarity ${Number(s.similarity).toFixed(2)}` : ''}` +
          `, frames ${s.start_frame}–${s.end_frame}`;
  }
});

$('follow').addEventListener('change', (e) => {
  viewer.follow = e.target.checked;
});
$('play').addEventListener('click', () => {
  viewer.play();
  $('play').textContent = viewer.playing ? 'Pause' : 'Play';
});
$('scrub').addEventListener('input', (e) => {
  viewer.play(false);
  $('play').textContent = 'Play';
  viewer.seek(Number(e.target.value));
});

function download(name, data, type) {
  const url = URL.createObjectURL(new Blob([data], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}
$('download-bvh').addEventListener('click', () => download('story2motion.bvh', s2m.bvh(), 'text/plain'));
$('download-glb').addEventListener('click', () => download('story2motion.glb', s2m.glb(), 'model/gltf-binary'));

async function generateFromPage() {
  $('generate').disabled = true;
  $('gen-error').hidden = true;
  setStatus('generating…', 'busy');
  // Let the status paint before the (synchronous) generation.
  await new Promise((ok) => requestAnimationFrame(() => setTimeout(ok, 0)));
  try {
    const r = await s2m.generate($('story').value, sceneArg());
    const secs = (r.frameCount / r.fps).toFixed(1);
    $('gen-time').textContent =
      `${r.frameCount} frames (${secs} s of motion) generated in ${r.ms.toFixed(0)} ms, ${BLENDS[r.blend] ?? r.blend}`;
    setStatus('ready', 'ready');
  } catch (e) {
    $('gen-error').textContent = String(e?.message ?? e);
    $('gen-error').hidden = false;
    setStatus('generation failed', 'error');
  } finally {
    $('generate').disabled = false;
  }
}
$('generate').addEventListener('click', generateFromPage);

// Whatever generates (the button or window.s2m.generate), the controls follow the view's motion.
const show = viewer.show.bind(viewer);
viewer.show = (motion) => {
  show(motion);
  const r = motion.result;
  buildTimeline(r);
  current = -1;
  currentSegment = -1;
  $('scrub').max = String(r.frameCount - 1);
  $('scrub').disabled = false;
  $('play').disabled = false;
  $('play').textContent = 'Pause';
  $('download-bvh').disabled = false;
  $('download-glb').disabled = false;
  const warnings = [...(r.report.warnings ?? []), ...(r.schedule?.warnings ?? [])];
  $('warnings').textContent = warnings.length ? `warnings: ${warnings.join('; ')}` : '';
  viewer.setFrame(0);
};

s2m.ready.then(
  () => {
    $('version').textContent = s2m.version();
    setStatus('ready', 'ready');
    mountBvhPanel($('bvh-panel'), s2m);
    generateFromPage();
  },
  (e) => {
    setStatus(`failed to load: ${e?.message ?? e}`, 'error');
    console.error('s2m: failed to load the module:', e);
  },
);
