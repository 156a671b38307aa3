// Loads the page's WASM build (www/pkg, --target web) into node.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

export const repo = fileURLToPath(new URL('../..', import.meta.url));
const pkg = await import(new URL('../../www/pkg/els_playground.js', import.meta.url));
pkg.initSync({ module: readFileSync(new URL('../../www/pkg/els_playground_bg.wasm', import.meta.url)) });
export const wasm = pkg;

// The explorer's module (the rate study, the map, the ensembles' members, the claims).
const explorerPkg = await import(new URL('../../www/pkg/els_explorer.js', import.meta.url));
explorerPkg.initSync({ module: readFileSync(new URL('../../www/pkg/els_explorer_bg.wasm', import.meta.url)) });
export const explorer = explorerPkg;

// The n-link module (the crate with every feature: the explorer's code and the
// n-link arm's runs).
const nlinkPkg = await import(new URL('../../www/pkg/els_nlink.js', import.meta.url));
nlinkPkg.initSync({ module: readFileSync(new URL('../../www/pkg/els_nlink_bg.wasm', import.meta.url)) });
export const nlink = nlinkPkg;
