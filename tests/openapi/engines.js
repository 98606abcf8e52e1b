// Fails (exit 1) when an installed package declares `engines` that exclude the Node and npm that
// scripts/deps.sh installs on Debian 12 (nodejs 18.20, npm 9.2), i.e. where `npm ci` would warn
// EBADENGINE and the linters would run on a Node they do not support.
//   node engines.js NODE_MODULES_DIR NODE_VERSION NPM_VERSION
'use strict';
const fs = require('fs');
const path = require('path');

const [root, node, npm] = process.argv.slice(2);
const semver = require(path.join(root, 'semver'));
const bad = [];
let total = 0;

function check(dir) {
  const manifest = path.join(dir, 'package.json');
  if (fs.existsSync(manifest)) {
    const m = JSON.parse(fs.readFileSync(manifest, 'utf8'));
    const e = m.engines && typeof m.engines === 'object' && !Array.isArray(m.engines) ? m.engines : {};
    total += 1;
    for (const [engine, version] of [['node', node], ['npm', npm]]) {
      if (e[engine] && !semver.satisfies(version, e[engine], { includePrerelease: true })) {
        bad.push(`${m.name}@${m.version} wants ${engine} ${e[engine]}`);
      }
    }
  }
  walk(path.join(dir, 'node_modules'));
}

function walk(dir) {
  if (!fs.existsSync(dir)) return;
  for (const name of fs.readdirSync(dir)) {
    if (name.startsWith('.')) continue;
    const p = path.join(dir, name);
    if (name.startsWith('@')) walk(p);
    else check(p);
  }
}

walk(root);
for (const line of bad) console.log(line);
console.log(`${total} packages; ${bad.length} declare engines without node ${node} / npm ${npm}`);
process.exit(bad.length === 0 && total > 0 ? 0 : 1);
