// A classic (non-module) script, loaded with <script src defer> before the page's module.
// Browsers block module scripts and WebAssembly on file:// pages, so a page opened from disk
// would say "Loading the simulator…" forever; a classic script still runs there and says why.
// It also speaks up if the simulator has not started after a while for any other reason.
// It only writes into the loading message: once the simulator mounts, that message is gone.

(function () {
  'use strict';

  var SLOW_MS = 8000;

  function loadingMessage() {
    return document.querySelector('#hillsim > .hs-loading');
  }

  function code(text) {
    var el = document.createElement('code');
    el.textContent = text;
    return el;
  }

  /** Replace the loading message by `parts` (strings and nodes). */
  function explain(parts) {
    var el = loadingMessage();
    if (!el) return; // the simulator has started
    while (el.firstChild) el.removeChild(el.firstChild);
    parts.forEach(function (part) { el.append(part); });
    el.classList.add('hs-loading-failed');
    el.setAttribute('role', 'alert');
  }

  if (location.protocol === 'file:') {
    explain([
      'hillsim cannot start from a file opened on disk: browsers block its JavaScript modules and WebAssembly on file:// pages. ',
      'Serve the folder instead (run ', code('make run'), ' in the hillsim folder and open ', code('http://127.0.0.1:8000/index.html'),
      '), or open ', code('dist/hillsim.html'), ', the single-file version, which works from disk (', code('make dist'), ' builds it).',
    ]);
    return;
  }
  setTimeout(function () {
    explain([
      'The simulator has not started yet. If this message stays, check that JavaScript and WebAssembly are enabled; ',
      'the browser console says what failed.',
    ]);
  }, SLOW_MS);
}());
