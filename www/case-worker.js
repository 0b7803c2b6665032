// The heavy runs' worker (started by www/heavy-runs.js): its own instance of the core.
import init, * as core from './pkg/hillsim.js';
import { serveCases } from './heavy-runs.js';
import { drawnColumns } from './decimate.js';

serveCases(self, init, core, drawnColumns);
