// The pages are valid HTML by html-validate (pinned in package.json), with its
// recommended rules.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { HtmlValidate } from 'html-validate';
import { repo } from './wasm.mjs';

for (const page of ['www/index.html', 'www/examples/course.html']) {
  test(`html-validate finds no error in ${page}`, async () => {
    const report = await new HtmlValidate({ extends: ['html-validate:recommended'] }).validateFile(join(repo, page));
    const errors = report.results.flatMap((r) => r.messages.map((m) => `${m.line}:${m.column} ${m.ruleId}: ${m.message}`));
    assert.deepEqual(errors, []);
  });
}
