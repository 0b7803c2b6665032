// embed.html: minimal chrome for iframes, configured by its query string (the same options as
// mount(): ?preset=…&hide=answer,numerics&lock=tau&answer=collapsed|shown|hidden) or a #s=… hash.
// In an iframe it reports its height to the host page ({ type: 'hillsim:height', height } by
// postMessage), so a few lines of host script can fit the frame to it (README, "Embedding").
import { mount } from './hillsim-app.js';
import { showStartupError } from './startup.js';
import { optionsFromQuery } from './classroom.js';

const el = document.getElementById('hillsim');
mount(el, { ...optionsFromQuery(location.search), hash: location.hash, compact: true, syncUrl: true })
  .catch((e) => showStartupError(el, e))
  .finally(reportHeight);

/** Tell the host page the content's height whenever it changes (nothing to do outside a frame). */
function reportHeight() {
  if (window.parent === window) return;
  let last = 0;
  const send = () => {
    const height = Math.ceil(document.documentElement.getBoundingClientRect().height);
    if (height === last) return;
    last = height;
    window.parent.postMessage({ type: 'hillsim:height', height }, '*');
  };
  new ResizeObserver(send).observe(document.body);
  send();
}
