// The experiments' worker (started by www/exp-runner.js): its own instance of the core.
import init, * as core from './pkg/hillsim.js';
import { serve } from './exp-runner.js';

serve(self, init, core);
