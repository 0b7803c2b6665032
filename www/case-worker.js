// The heavy runs' worker (started by www/heavy-runs.js): its own instance of the core.
import init, * as core from './pkg/hillsim.js';
import { serveCases } from './heavy-runs.js';

serveCases(self, init, core);
