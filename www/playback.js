// Playback clock: Play/Pause, a scrub slider and slow-motion speeds. It only keeps time;
// the app draws whatever time it reports (onTime) once per animation frame.

import { h, uniqueId } from './dom.js';
import { fmt } from './format.js';

export const SPEEDS = [0.1, 0.25, 0.5, 1];
export const DEFAULT_SPEED = 0.25;
const SCRUB_STEPS = 1000;

export class Playback {
  constructor(onTime, speed = DEFAULT_SPEED) {
    this.onTime = onTime;
    this.t = 0;
    this.tMax = 1;
    this.speed = speed;
    this.playing = false;
    this.frame = 0;
    this.last = 0;
    const scrubId = uniqueId('hs-scrub');
    const speedId = uniqueId('hs-speed');
    this.button = h('button', { type: 'button', class: 'hs-btn hs-play', text: 'Play', on: { click: () => this.toggle() } });
    this.scrub = h('input', { type: 'range', id: scrubId, class: 'hs-range hs-scrub', min: '0', max: String(SCRUB_STEPS), step: '1', value: '0' });
    this.scrub.addEventListener('input', () => {
      this.pause();
      this.onScrub?.();
      this.seek((Number(this.scrub.value) / SCRUB_STEPS) * this.tMax);
    });
    this.speedSelect = h('select', { id: speedId, class: 'hs-select' },
      SPEEDS.map((s) => h('option', { value: String(s), text: `${s}×` })));
    this.speedSelect.value = String(speed);
    this.speedSelect.addEventListener('change', () => { this.speed = Number(this.speedSelect.value); this.onSpeed?.(this.speed); });
    this.timeText = h('output', { class: 'hs-time', attrs: { 'aria-live': 'off', for: scrubId } });
    this.el = h('div', { class: 'hs-playback' },
      this.button,
      h('label', { htmlFor: scrubId, class: 'hs-label hs-sr', text: 'Time' }),
      this.scrub,
      this.timeText,
      h('label', { htmlFor: speedId, class: 'hs-label', text: 'Speed' }),
      this.speedSelect);
    this.tick = this.tick.bind(this);
    this.showTime();
  }

  setDuration(tMax) {
    this.tMax = tMax > 0 ? tMax : 1;
    if (this.t > this.tMax) this.t = this.tMax;
    this.showTime();
  }

  setSpeed(speed) {
    this.speed = speed;
    this.speedSelect.value = String(speed);
  }

  toggle() {
    if (this.playing) this.pause(); else this.play();
  }

  play() {
    if (this.playing) return;
    if (this.t >= this.tMax) this.t = 0; // replay from the start
    this.playing = true;
    this.button.textContent = 'Pause';
    this.last = performance.now();
    this.frame = requestAnimationFrame(this.tick);
  }

  pause() {
    if (!this.playing) return;
    this.playing = false;
    this.button.textContent = 'Play';
    cancelAnimationFrame(this.frame);
  }

  seek(t) {
    this.t = Math.max(0, Math.min(this.tMax, t));
    this.showTime();
    this.onTime(this.t);
  }

  tick(now) {
    if (!this.playing) return;
    // cap a frame at 100 ms so a background tab does not jump to the end
    const dt = Math.min(0.1, (now - this.last) / 1000);
    this.last = now;
    this.t = Math.min(this.tMax, this.t + dt * this.speed);
    this.showTime();
    this.onTime(this.t);
    if (this.t >= this.tMax) this.pause();
    else this.frame = requestAnimationFrame(this.tick);
  }

  showTime() {
    this.scrub.value = String(Math.round((this.t / this.tMax) * SCRUB_STEPS));
    this.scrub.setAttribute('aria-valuetext', `${fmt(this.t)} s`);
    this.timeText.textContent = `t = ${this.t.toFixed(3)} s`;
  }

  destroy() {
    this.pause();
  }
}
