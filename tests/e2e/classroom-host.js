import { mount } from '../../www/hillsim-app.js';

window.hillsimMounted = mount(document.getElementById('mounted'), {
  preset: 'assignment-part2', compact: true, lock: ['k_se', 'mass'], hide: 'results,start', answer: 'shown',
});
