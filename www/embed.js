// embed.html: minimal chrome for iframes, configured by ?preset=… or a #s=… hash.
import { mount } from './hillsim-app.js';
import { showStartupError } from './startup.js';

const el = document.getElementById('hillsim');
const preset = new URLSearchParams(location.search).get('preset') || undefined;
mount(el, { preset, hash: location.hash, compact: true, syncUrl: true }).catch((e) => showStartupError(el, e));
