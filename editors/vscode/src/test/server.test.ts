import { strict as assert } from "assert";
import * as fs from "fs";
import * as os from "os";
import * as path from "path";
import { test } from "node:test";
import { checkServer, documentSelector, notFoundMessage, resolveCommand, stoppedMessage } from "../server";

function fakeCommand(dir: string, name: string, mode = 0o755): string {
  const file = path.join(dir, name);
  fs.writeFileSync(file, "#!/bin/sh\n");
  fs.chmodSync(file, mode);
  return file;
}

const posix = process.platform !== "win32";

test("a bare name is found on PATH, the first directory first", { skip: !posix }, () => {
  const a = fs.mkdtempSync(path.join(os.tmpdir(), "etr-a-"));
  const b = fs.mkdtempSync(path.join(os.tmpdir(), "etr-b-"));
  const inB = fakeCommand(b, "etrobo-dsl");
  assert.equal(resolveCommand(undefined, { PATH: [a, b].join(path.delimiter) }), inB);
  const inA = fakeCommand(a, "etrobo-dsl");
  assert.equal(resolveCommand("etrobo-dsl", { PATH: [a, b].join(path.delimiter) }), inA);
});

test("a file that is not executable does not count", { skip: !posix }, () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "etr-x-"));
  fakeCommand(dir, "etrobo-dsl", 0o644);
  assert.equal(resolveCommand("etrobo-dsl", { PATH: dir }), undefined);
});

test("nothing on PATH: undefined, and the message says how to install", () => {
  assert.equal(resolveCommand("etrobo-dsl", { PATH: "" }), undefined);
  const message = notFoundMessage("");
  assert.match(message, /'etrobo-dsl' was not found/);
  assert.match(message, /pip install 'etrobo-dsl\[lsp\]'/);
  assert.match(message, /etroboDsl\.server\.path/);
});

test("a relative path is taken from the workspace folder; ~ is home", { skip: !posix }, () => {
  const ws = fs.mkdtempSync(path.join(os.tmpdir(), "etr-ws-"));
  fs.mkdirSync(path.join(ws, ".venv", "bin"), { recursive: true });
  const venv = fakeCommand(path.join(ws, ".venv", "bin"), "etrobo-dsl");
  assert.equal(resolveCommand(".venv/bin/etrobo-dsl", { PATH: "" }, ws), venv);
  assert.equal(resolveCommand("./.venv/bin/etrobo-dsl", { PATH: "" }, ws), venv);
  assert.equal(resolveCommand("other/etrobo-dsl", { PATH: "" }, ws), undefined);
  assert.equal(resolveCommand("~/.venv/bin/etrobo-dsl", { PATH: "", HOME: ws }), venv);
});

test("the selector: every .etr document, and YAML only where a pattern says so", () => {
  const selector = documentSelector(["**/*.strategy.yaml", "  ", "**/strategies/*_course.yaml"]);
  assert.deepEqual(selector, [
    { scheme: "file", language: "etr" },
    { scheme: "untitled", language: "etr" },
    { scheme: "file", language: "yaml", pattern: "**/*.strategy.yaml" },
    { scheme: "file", language: "yaml", pattern: "**/strategies/*_course.yaml" },
  ]);
  assert.equal(documentSelector(undefined).length, 2);
});

test("package.json: the defaults the code and the README rely on", () => {
  const manifest = JSON.parse(fs.readFileSync(path.join(__dirname, "..", "..", "package.json"), "utf8"));
  const props = manifest.contributes.configuration.properties;
  assert.equal(props["etroboDsl.server.path"].default, "etrobo-dsl");
  assert.deepEqual(props["etroboDsl.yaml.files"].default, ["**/*.strategy.yaml", "**/*.strategy.yml"]);
  const schema = manifest.contributes.yamlValidation[0];
  assert.deepEqual(schema.fileMatch, ["*.strategy.yaml", "*.strategy.yml"]);
  assert.ok(fs.existsSync(path.join(__dirname, "..", "..", schema.url)), schema.url);
});

test("the stopped message carries what the server said, e.g. the missing [lsp] extra", () => {
  const said = "etrobo-dsl: error: the language server needs pygls and lsprotocol (lsprotocol is missing)\n" +
    "  hint: pip install 'etrobo-dsl[lsp]'\n";
  const message = stoppedMessage("noise\n".repeat(5) + said);
  assert.match(message, /stopped: error: the language server needs pygls and lsprotocol \(lsprotocol is missing\) hint: pip install 'etrobo-dsl\[lsp\]'\./);
  assert.doesNotMatch(message, /noise/);
  assert.match(stoppedMessage(""), /^etrobo-dsl: the language server stopped\. See Output/);
});

test("checkServer: a server that cannot run says why; a working one exits at the end of its input", { skip: !posix }, async () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "etr-chk-"));
  const broken = path.join(dir, "broken");
  fs.writeFileSync(broken, "#!/bin/sh\necho \"etrobo-dsl: error: the language server needs pygls and lsprotocol\" >&2\n" +
    "echo \"  hint: pip install 'etrobo-dsl[lsp]'\" >&2\nexit 2\n");
  fs.chmodSync(broken, 0o755);
  const bad = await checkServer(broken, dir);
  assert.equal(bad.code, 2);
  assert.match(stoppedMessage(bad.stderr), /needs pygls and lsprotocol hint: pip install 'etrobo-dsl\[lsp\]'/);
  const working = path.join(dir, "working");
  fs.writeFileSync(working, "#!/bin/sh\ncat > /dev/null\nexit 0\n");
  fs.chmodSync(working, 0o755);
  assert.deepEqual(await checkServer(working, dir), { code: 0, stderr: "" });
  const hanging = path.join(dir, "hanging");
  fs.writeFileSync(hanging, "#!/bin/sh\nexec sleep 30\n");
  fs.chmodSync(hanging, 0o755);
  assert.equal((await checkServer(hanging, dir, 300)).code, 0);
});
