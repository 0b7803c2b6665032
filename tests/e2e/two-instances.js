import { mount } from '../../www/hillsim-app.js';

window.hillsimInstances = Promise.all([
  mount(document.getElementById('first'), { preset: 'assignment-part1', compact: true }),
  mount(document.getElementById('second'), { preset: 'assignment-part2', compact: true }),
]);
