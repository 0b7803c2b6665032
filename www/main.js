// index.html: the full page, with its state kept in the URL hash; the query string takes the
// same instructor options as embed.html (?preset=…&hide=…&lock=…&answer=…).
import { mount } from './hillsim-app.js';
import { showStartupError } from './startup.js';
import { optionsFromQuery } from './classroom.js';

const el = document.getElementById('hillsim');
mount(el, { ...optionsFromQuery(location.search), hash: location.hash, syncUrl: true }).catch((e) => showStartupError(el, e));
