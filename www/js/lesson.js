// The lesson mode: `?lesson=NAME` fetches lessons/NAME.json, has the module read
// and check it (LessonPlan, the library's reader, the one `els lesson check` runs,
// in the explorer's module, which lesson mode loads at start)
// and shows it in a panel: the title, "step N of M", the step's text, previous and
// next, the question (options or a number with its unit; the hint after a wrong
// answer, the explanation after the right one), the check's goal and its result
// in words after each run, and the score (questions right and checks passed over
// their number). A step's set-up goes through the model's own paths (preset,
// fields, schemes, charts, window, locked fields), so locks hold. In an embed the
// panel's events go to the parent: `lesson-step` { index, title }, `lesson-answer`
// { step, correct, answer }, `lesson-check` { step, passed, words } and
// `lesson-score` { score, max, completed } (steps counted from 0). The lesson's
// progress (the step, the questions answered right, the checks passed) is part of
// the page's saved state (saved-state.js) and is taken back from one (`resume`). A
// lesson that cannot be fetched or read says why in words, and the page opens as
// usual.
// Documented in docs/embedding.md, "Lessons".
import { $ } from './dom.js';

/** An element `tag` with the text `text`. */
function textElement(tag, text) {
  const e = document.createElement(tag);
  e.textContent = text;
  return e;
}

/** A step's text as paragraphs (blank-line separated), `code` spans as code. */
function paragraphs(text) {
  return text.split(/\n\s*\n/).map((para) => {
    const p = document.createElement('p');
    para.split('`').forEach((piece, i) => p.append(i % 2 ? textElement('code', piece) : piece));
    return p;
  });
}

export class LessonPanel {
  /** Shows the lesson the URL of `model` names, applying its steps through
   *  `toolbar` and running them in `session`; events go through `embed`.
   *  `reader()` resolves to the module's LessonPlan class. */
  constructor(model, session, toolbar, embed, reader) {
    this.model = model;
    this.session = session;
    this.toolbar = toolbar;
    this.embed = embed;
    this.reader = reader;
    this.plan = null;
  }

  /** Fetches, reads and checks the lesson, and sets the page up for its first step
   *  (the page's first run then runs it). */
  async open() {
    const name = this.model.state.lesson;
    if (!name) return;
    const section = $('lesson');
    section.hidden = false;
    let text;
    let LessonPlan;
    try {
      LessonPlan = await this.reader();
    } catch (err) {
      this.refuse(`The lesson “${name}” could not be opened: the module that reads lessons failed to load (${err.message ?? err}). The playground opens as usual.`);
      return;
    }
    try {
      const response = await fetch(new URL(`lessons/${name}.json`, document.baseURI));
      if (!response.ok) throw new Error(`the server answered ${response.status}`);
      text = await response.text();
    } catch (err) {
      this.refuse(`The lesson “${name}” could not be fetched (${err.message ?? err}); the playground opens as usual.`);
      return;
    }
    try {
      this.plan = new LessonPlan(text);
    } catch (err) {
      this.refuse(`The lesson “${name}” cannot be used: ${err.message ?? err}. The playground opens as usual.`);
      return;
    }
    this.lesson = this.plan.lesson();
    // The charts a step does not name are the URL's.
    this.linkPlots = this.model.state.plots;
    this.right = new Set();
    this.passed = new Set();
    this.max = this.lesson.steps.filter((s) => s.question).length + this.lesson.steps.filter((s) => s.check).length;
    const ascending = (set) => [...set].sort((a, b) => a - b);
    this.model.lesson = {
      name,
      steps: this.lesson.steps,
      progress: () => ({ name, step: this.index, answered: ascending(this.right), passed: ascending(this.passed) }),
    };
    this.build();
    this.show(0, false);
  }

  /** Takes the lesson's `progress` from a saved state the page has just restored
   *  (checked against this lesson: saved-state.js): its step is shown with the
   *  restored state as it is (the charts and locks of the step's set-up, not its
   *  fields), its answers and checks count, and the step and the score are posted.
   *  Null (a state without a lesson's progress) leaves the lesson where it is. */
  resume(progress) {
    if (!progress || !this.lesson) return;
    this.right = new Set(progress.answered);
    this.passed = new Set(progress.passed);
    this.render(progress.step);
    const scene = this.lesson.steps.slice(0, progress.step + 1).findLast((s) => s.sets_up)?.scene;
    this.model.state.plots = scene?.charts ?? this.linkPlots;
    this.model.lessonLocked = [...(scene?.locked ?? [])];
    this.toolbar.limitControls();
    this.toolbar.showSections();
    this.begin();
  }

  /** Says why there is no lesson, in the panel. */
  refuse(message) {
    const p = textElement('p', message);
    p.className = 'note warning';
    $('lesson').replaceChildren(p);
  }

  /** After the embed API is built: the first step's event and the score. */
  begin() {
    if (!this.lesson) return;
    this.embed.emit('lesson-step', { index: this.index, title: this.step().title });
    this.score();
  }

  build() {
    $('lesson-title').textContent = this.lesson.title;
    $('lesson-summary').textContent = this.lesson.summary;
    $('lesson-summary').hidden = !this.lesson.summary;
    $('lesson-prev').addEventListener('click', () => this.go(this.index - 1));
    $('lesson-next').addEventListener('click', () => this.go(this.index + 1));
    $('lesson-question').addEventListener('submit', (e) => {
      e.preventDefault();
      this.answer();
    });
  }

  step() {
    return this.lesson.steps[this.index];
  }

  /** Shows step `index` and its event, and runs its set-up. */
  go(index) {
    if (index < 0 || index >= this.lesson.steps.length) return;
    this.show(index, true);
    this.embed.emit('lesson-step', { index, title: this.step().title });
    $('lesson-step-title').focus();
  }

  /** Shows step `index`, applying its set-up (and running it when `run`). */
  show(index, run) {
    const step = this.render(index);
    if (step.sets_up) {
      this.apply(step.scene);
      if (run) this.session.refresh();
    } else if (step.check && this.session.done) {
      this.runFinished();
    }
  }

  /** Shows step `index` in the panel (its text, question and check) and returns it. */
  render(index) {
    this.index = index;
    const step = this.step();
    const n = this.lesson.steps.length;
    $('lesson-count').textContent = `Step ${index + 1} of ${n}`;
    $('lesson-step-title').textContent = step.title;
    $('lesson-text').replaceChildren(...paragraphs(step.text));
    $('lesson-prev').disabled = index === 0;
    $('lesson-next').disabled = index === n - 1;
    this.showQuestion(step.question);
    $('lesson-check').hidden = !step.check;
    $('lesson-goal').textContent = step.check?.goal ?? '';
    $('lesson-result').textContent = step.check ? 'The check runs when the runs are done.' : '';
    return step;
  }

  /** Sets the page up as `scene` says, as the course page may (the URL's locked
   *  fields keep their values), and locks the fields it names. */
  apply(scene) {
    const { model, toolbar } = this;
    const plant = model.presets.find((p) => p.name === scene.preset).plant;
    if (plant !== model.plant.name) {
      model.switchPlant(plant);
      toolbar.buildFieldControls();
    }
    model.lessonLocked = [];
    model.state.overrides = model.hold(scene.preset, scene.fields, 'course').overrides;
    model.state.preset = scene.preset;
    model.state.schemes = [...scene.schemes];
    model.state.plots = scene.charts ?? this.linkPlots;
    model.state.window = scene.window;
    model.lessonLocked = [...scene.locked];
    toolbar.checkSchemeBoxes();
    toolbar.showView();
    toolbar.limitControls();
    toolbar.showSections();
  }

  showQuestion(question) {
    const form = $('lesson-question');
    form.hidden = !question;
    $('lesson-feedback').textContent = '';
    const body = $('lesson-answer');
    body.replaceChildren();
    if (!question) return;
    $('lesson-prompt').textContent = question.prompt;
    if (question.kind === 'choice') {
      question.options.forEach((option, i) => {
        const label = document.createElement('label');
        label.className = 'lesson-option';
        const input = document.createElement('input');
        input.type = 'radio';
        input.name = 'lesson-option';
        input.value = String(i);
        label.append(input, ` ${option}`);
        body.append(label);
      });
    } else {
      const label = textElement('label', 'Your answer');
      label.htmlFor = 'lesson-number';
      const input = document.createElement('input');
      input.id = 'lesson-number';
      input.type = 'text';
      input.inputMode = 'decimal';
      input.autocomplete = 'off';
      input.size = 10;
      body.append(label, ' ', input);
      if (question.unit) body.append(' ', textElement('span', question.unit));
    }
  }

  /** Grades the answer given against the current runs. */
  answer() {
    const question = this.step().question;
    const given = question.kind === 'choice'
      ? document.querySelector('input[name=lesson-option]:checked')?.value
      : $('lesson-number').value;
    if (given === undefined || given.trim() === '') {
      $('lesson-feedback').textContent = question.kind === 'choice' ? 'Choose one of the options.' : 'Type a number first.';
      return;
    }
    if (question.kind === 'number' && !this.session.done) {
      $('lesson-feedback').textContent = 'The runs are not done yet: answer once they are.';
      return;
    }
    const { metrics } = this.session.snapshot();
    let grade;
    try {
      grade = this.plan.grade(this.index, given, this.session.scenarioUsed ?? null, metrics);
    } catch (err) {
      $('lesson-feedback').textContent = `The answer could not be graded: ${err.message ?? err}`;
      return;
    }
    if (grade.verdict === 'undecided') {
      $('lesson-feedback').textContent = grade.words;
      return;
    }
    const correct = grade.verdict === 'holds';
    $('lesson-feedback').textContent = correct ? `${grade.words} ${question.explain}` : `${grade.words} Hint: ${question.hint}`;
    this.embed.emit('lesson-answer', { step: this.index, correct, answer: given });
    if (correct && !this.right.has(this.index)) {
      this.right.add(this.index);
      this.score();
    }
  }

  /** After every run: the current step's check on the runs, in words. */
  runFinished() {
    if (!this.plan) return;
    const check = this.step().check;
    if (!check) return;
    const { metrics } = this.session.snapshot();
    let result;
    try {
      result = this.plan.check(this.index, this.session.scenarioUsed, metrics);
    } catch (err) {
      $('lesson-result').textContent = `The check could not be judged on these runs: ${err.message ?? err}`;
      return;
    }
    const passed = result.verdict === 'holds';
    $('lesson-result').textContent = passed ? `Done: ${result.words}` : `Not yet: ${result.words} Hint: ${check.hint}`;
    $('lesson-check').dataset.passed = String(passed);
    this.embed.emit('lesson-check', { step: this.index, passed, words: result.words });
    if (passed && !this.passed.has(this.index)) {
      this.passed.add(this.index);
      this.score();
    }
  }

  /** Shows the score and posts it. */
  score() {
    const score = this.right.size + this.passed.size;
    const completed = score === this.max;
    $('lesson-score').textContent = `Score: ${score} of ${this.max}${completed ? ' — lesson complete' : ''}`;
    this.embed.emit('lesson-score', { score, max: this.max, completed });
  }
}
