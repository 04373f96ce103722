// The demo page: installs window.s2m, then wires the page's panels to it.
import './style.css';
import { installApi } from './s2m.js';
import { mountBvhPanel } from './bvh-panel.js';

const s2m = installApi(window);
const status = document.getElementById('status');

s2m.ready.then(
  () => {
    document.getElementById('version').textContent = s2m.version();
    status.textContent = 'ready';
    status.dataset.state = 'ready';
    mountBvhPanel(document.getElementById('bvh-panel'), s2m);
  },
  (e) => {
    status.textContent = `failed to load: ${e?.message ?? e}`;
    status.dataset.state = 'error';
    console.error('s2m: failed to load the module:', e);
  },
);
