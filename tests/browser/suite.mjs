// Every browser test file in one process, sharing one server and one chromium
// (harness.mjs) instead of starting them for each file and suite:
// `node --test tests/browser/suite.mjs`. A file still runs on its own with
// `node --test tests/browser/NAME.test.mjs`.
import { after } from 'node:test';
import { holdBrowser } from './harness.mjs';
import './a11y.test.mjs';
import './claims.test.mjs';
import './course.test.mjs';
import './embed.test.mjs';
import './explorer.test.mjs';
import './first-load.test.mjs';
import './hardening.test.mjs';
import './lesson.test.mjs';
import './live.test.mjs';
import './look.test.mjs';
import './packages.test.mjs';
import './playground.test.mjs';
import './sampled.test.mjs';
import './saved-state.test.mjs';

after(holdBrowser());
