// index.html: the full page, with its state kept in the URL hash.
import { mount } from './hillsim-app.js';
import { showStartupError } from './startup.js';

const el = document.getElementById('hillsim');
mount(el, { hash: location.hash, syncUrl: true }).catch((e) => showStartupError(el, e));
