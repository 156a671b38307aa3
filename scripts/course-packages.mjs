// Course packages: for each lesson in lessons/, a SCORM 1.2 zip, a SCORM 2004 (4th
// edition) zip and a cmi5 zip, each holding the static site, the launcher of its
// kind (course/) and its manifest (imsmanifest.xml or cmi5.xml). The launcher frames
// the playground in lesson mode and reports to the LMS (docs/embedding.md, "Course
// packages"). The zips are the same bytes for the same site: files in path order,
// one fixed time stamp.
//
// `node scripts/course-packages.mjs SITE OUT` packages the built site SITE (dist/,
// as `npm run build` writes it) into OUT; `coursePackages(files, lessons, out)` is
// the same for the tests, on files gathered from anywhere (`siteFiles`).
import { mkdirSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { basename, extname, join, relative, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';
import { zipSync } from 'fflate';

const repo = resolve(fileURLToPath(import.meta.url), '../..');
/** One time stamp for every entry (the zip's DOS time, read in local time), so that
 *  a package does not change with the time it was built. */
const STAMP = new Date(2026, 0, 1);
/** What a package leaves out of the site: the precompressed copies, the embedding
 *  examples and the packages themselves. */
const LEFT_OUT = [/\.(br|gz)$/, /^examples\//, /^packages\//];
/** The kinds of package, with the launcher each starts and the suffix of its zip. */
export const KINDS = [
  { kind: 'scorm12', launcher: 'course/scorm.html', script: 'scorm.js', scorm: '1.2' },
  { kind: 'scorm2004', launcher: 'course/scorm.html', script: 'scorm.js', scorm: '2004' },
  { kind: 'cmi5', launcher: 'course/cmi5.html', script: 'cmi5.js' },
];

/** Every file under `dir` as [path relative to it with '/', absolute path]. */
function walk(dir) {
  return readdirSync(dir, { withFileTypes: true, recursive: true })
    .filter((e) => e.isFile())
    .map((e) => {
      const file = join(e.parentPath, e.name);
      return [relative(dir, file).split(sep).join('/'), file];
    });
}

/** The site's files, { zip path: bytes }, from `roots` ({ prefix: folder }, a
 *  prefix '' or ending in '/'), without what a package leaves out. */
export function siteFiles(roots) {
  const files = {};
  for (const [prefix, dir] of Object.entries(roots)) {
    for (const [path, file] of walk(dir)) {
      const at = prefix + path;
      if (!LEFT_OUT.some((re) => re.test(at)) && basename(at) !== '.gitignore') files[at] = readFileSync(file);
    }
  }
  return files;
}

/** The lessons in `dir`: [{ name, title, summary }]. */
export function readLessons(dir) {
  return readdirSync(dir)
    .filter((f) => extname(f) === '.json')
    .sort()
    .map((f) => {
      const lesson = JSON.parse(readFileSync(join(dir, f), 'utf8'));
      return { name: basename(f, '.json'), title: lesson.title, summary: lesson.summary ?? '' };
    });
}

const xml = (text) => String(text).replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;').replace(/"/g, '&quot;');

/** The launcher page of a package: the lesson's name and the package's kind as data
 *  attributes that the launcher's script reads. Only cmi5's may connect elsewhere:
 *  to the record store its launch link names. */
export function launcherPage({ title, script, lesson, scorm }) {
  const connect = scorm ? "'self'" : "'self' https: http:";
  return `<!DOCTYPE html>
<html lang="en" data-lesson="${xml(lesson)}"${scorm ? ` data-scorm="${scorm}"` : ''}>
<head>
  <meta charset="utf-8">
  <meta name="viewport" content="width=device-width, initial-scale=1">
  <meta http-equiv="Content-Security-Policy" content="default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; object-src 'none'; connect-src ${connect}">
  <title>${xml(title)}</title>
  <link rel="icon" href="data:,">
  <link rel="stylesheet" href="course.css">
  <script type="module" src="${script}"></script>
</head>
<body>
  <p id="course-status" role="status">Starting the lesson…</p>
  <iframe id="playground" title="${xml(title)}: the ELS playground's lesson"></iframe>
</body>
</html>
`;
}

/** The SCORM manifest of `lesson` for SCORM `scorm` ('1.2' or '2004'), listing `paths`. */
function scormManifest(lesson, scorm, paths) {
  const v12 = scorm === '1.2';
  const ns = v12
    ? 'xmlns="http://www.imsproject.org/xsd/imscp_rootv1p1p2" xmlns:adlcp="http://www.adlnet.org/xsd/adlcp_rootv1p2"'
    : 'xmlns="http://www.imsglobal.org/xsd/imscp_v1p1" xmlns:adlcp="http://www.adlnet.org/xsd/adlcp_v1p3"';
  const files = paths.map((p) => `      <file href="${xml(encodeURI(p))}"/>`).join('\n');
  return `<?xml version="1.0" encoding="UTF-8"?>
<manifest identifier="els-playground-${xml(lesson.name)}" version="1" ${ns}>
  <metadata>
    <schema>ADL SCORM</schema>
    <schemaversion>${v12 ? '1.2' : '2004 4th Edition'}</schemaversion>
  </metadata>
  <organizations default="organization">
    <organization identifier="organization">
      <title>${xml(lesson.title)}</title>
      <item identifier="lesson" identifierref="launcher">
        <title>${xml(lesson.title)}</title>
      </item>
    </organization>
  </organizations>
  <resources>
    <resource identifier="launcher" type="webcontent" ${v12 ? 'adlcp:scormtype' : 'adlcp:scormType'}="sco" href="course/scorm.html">
${files}
    </resource>
  </resources>
</manifest>
`;
}

/** The cmi5 course structure of `lesson`: one assignable unit, the launcher,
 *  satisfied once the lesson is completed. */
function cmi5Structure(lesson) {
  const id = `urn:els-playground:lesson:${lesson.name}`;
  const words = (tag, text) => `<${tag}><langstring lang="en-US">${xml(text)}</langstring></${tag}>`;
  return `<?xml version="1.0" encoding="utf-8"?>
<courseStructure xmlns="https://w3id.org/xapi/profiles/cmi5/v1/CourseStructure.xsd">
  <course id="${id}">
    ${words('title', lesson.title)}
    ${words('description', lesson.summary || lesson.title)}
  </course>
  <au id="${id}:au" moveOn="Completed" launchMethod="AnyWindow">
    ${words('title', lesson.title)}
    ${words('description', lesson.summary || lesson.title)}
    <url>course/cmi5.html</url>
  </au>
</courseStructure>
`;
}

/** The zip's bytes of `files` ({ path: bytes }), in path order, one time stamp. */
function zip(files) {
  const sorted = Object.fromEntries(Object.keys(files).sort().map((p) => [p, [files[p], { mtime: STAMP }]]));
  return zipSync(sorted, { level: 9 });
}

/**
 * Writes, into `out`, `NAME-scorm12.zip`, `NAME-scorm2004.zip` and `NAME-cmi5.zip`
 * for every lesson of `lessons` ([{ name, title, summary }]) on the site `files`
 * ({ path: bytes }, index.html at its root); returns [{ file, bytes }].
 */
export function coursePackages(files, lessons, out) {
  mkdirSync(out, { recursive: true });
  const course = (names) => Object.fromEntries(names.map((f) => [`course/${f}`, readFileSync(join(repo, 'course', f))]));
  const written = [];
  for (const lesson of lessons) {
    for (const { kind, launcher, script, scorm } of KINDS) {
      const page = launcherPage({ title: lesson.title, script, lesson: lesson.name, scorm });
      const content = { ...files, ...course(['course.css', 'launcher.js', script]), [launcher]: Buffer.from(page) };
      const paths = Object.keys(content).sort();
      const manifest = kind === 'cmi5'
        ? { 'cmi5.xml': Buffer.from(cmi5Structure(lesson)) }
        : { 'imsmanifest.xml': Buffer.from(scormManifest(lesson, scorm, paths)) };
      const bytes = zip({ ...content, ...manifest });
      const file = join(out, `${lesson.name}-${kind}.zip`);
      writeFileSync(file, bytes);
      written.push({ file, bytes: bytes.length });
    }
  }
  return written;
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const [site, out] = process.argv.slice(2);
  if (!site || !out) {
    console.error('usage: node scripts/course-packages.mjs SITE OUT (SITE: the built site, as npm run build writes dist/)');
    process.exit(2);
  }
  const written = coursePackages(siteFiles({ '': site }), readLessons(join(site, 'lessons')), out);
  const total = written.reduce((sum, w) => sum + w.bytes, 0);
  console.log(`[build] ${written.length} course packages in ${out} (${(total / 2 ** 20).toFixed(1)} MiB): ${written.map((w) => basename(w.file)).join(', ')}`);
}
