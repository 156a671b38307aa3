// The pages, and the course packages' launcher pages, are valid HTML by
// html-validate (pinned in package.json), with its recommended rules.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { HtmlValidate } from 'html-validate';
import { repo } from './wasm.mjs';
import { KINDS, launcherPage } from '../../scripts/course-packages.mjs';

const problems = (report) => report.results.flatMap((r) => r.messages.map((m) => `${m.line}:${m.column} ${m.ruleId}: ${m.message}`));

for (const page of ['www/index.html', 'www/examples/course.html']) {
  test(`html-validate finds no error in ${page}`, async () => {
    const report = await new HtmlValidate({ extends: ['html-validate:recommended'] }).validateFile(join(repo, page));
    assert.deepEqual(problems(report), []);
  });
}

for (const { kind, script, scorm } of KINDS) {
  test(`html-validate finds no error in the ${kind} package's launcher page`, async () => {
    const page = launcherPage({ title: 'Barrier or gain? The matched-gain control', script, lesson: 'barrier-or-gain', scorm });
    const report = await new HtmlValidate({ extends: ['html-validate:recommended'] }).validateString(page);
    assert.deepEqual(problems(report), []);
  });
}
