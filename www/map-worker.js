// A map worker (started by www/map-pool.js): its own instance of the core.
import init, * as core from './pkg/hillsim.js';
import { serveMaps } from './map-pool.js';

serveMaps(self, init, core);
