// Bundles the operator console into the build tree (called by CMake, see
// CMakeLists.txt): src/main.js -> app.js + app.css with esbuild, index.html and
// login.html copied. Fails if the bundle uses a source file CMake does not list, so
// incremental builds can never serve a stale console.
//
//   node build.cjs --src DIR --out DIR [--declared file...]
"use strict";
const fs = require("fs");
const path = require("path");
const esbuild = require("esbuild");

function args() {
  const a = process.argv.slice(2);
  const o = { declared: [] };
  for (let i = 0; i < a.length; i++) {
    if (a[i] === "--src") o.src = a[++i];
    else if (a[i] === "--out") o.out = a[++i];
    else if (a[i] === "--declared") o.declared = a.slice(i + 1);
  }
  if (!o.src || !o.out) throw new Error("usage: node build.cjs --src DIR --out DIR [--declared file...]");
  return o;
}

function main() {
  const o = args();
  fs.mkdirSync(o.out, { recursive: true });
  const result = esbuild.buildSync({
    entryPoints: { app: path.join(o.src, "main.js") },
    bundle: true,
    format: "esm",
    target: ["chrome100", "firefox100", "safari15"],
    outdir: o.out,
    minify: true,
    sourcemap: "linked",
    legalComments: "linked",
    nodePaths: (process.env.NODE_PATH || "").split(path.delimiter).filter(Boolean),
    metafile: true,
    logLevel: "warning",
  });
  for (const page of ["index.html", "login.html"]) fs.copyFileSync(path.join(o.src, page), path.join(o.out, page));
  if (o.declared.length) {
    const declared = new Set(o.declared.map((f) => path.resolve(f)));
    const missing = Object.keys(result.metafile.inputs)
      .map((f) => path.resolve(f))
      .filter((f) => f.startsWith(path.resolve(o.src) + path.sep) && !declared.has(f));
    if (missing.length) {
      console.error(`build.cjs: these console sources are bundled but not listed in hmi_bridge/web/CMakeLists.txt ` +
        `(console_sources), so changes to them would not rebuild the console:\n  ${missing.join("\n  ")}`);
      process.exit(1);
    }
  }
  const size = (f) => (fs.statSync(path.join(o.out, f)).size / 1024).toFixed(0);
  console.log(`operator console: ${o.out}/app.js ${size("app.js")} KiB, app.css ${size("app.css")} KiB`);
}

try {
  main();
} catch (e) {
  console.error(e.message || e);
  process.exit(1);
}
