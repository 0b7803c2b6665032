// The README's host script (an LMS page would inline it): fit each hillsim iframe to the
// height its page reports.
addEventListener('message', (e) => {
  if (!e.data || e.data.type !== 'hillsim:height') return;
  for (const frame of document.querySelectorAll('iframe.hillsim')) {
    if (frame.contentWindow === e.source) frame.style.height = `${e.data.height}px`;
  }
});
