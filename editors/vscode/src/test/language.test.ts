import { strict as assert } from "assert";
import * as fs from "fs";
import * as path from "path";
import { test } from "node:test";

const root = path.join(__dirname, "..", "..");
const config = JSON.parse(fs.readFileSync(path.join(root, "language-configuration.json"), "utf8"));

test("comments are # line comments; brackets pair and auto-close", () => {
  assert.equal(config.comments.lineComment, "#");
  assert.deepEqual(config.brackets, [["{", "}"], ["(", ")"]]);
  const pairs = config.autoClosingPairs.map((p: { open: string; close: string }) => p.open + p.close);
  assert.deepEqual(pairs, ["{}", "()", '""']);
});

test("indentation: one level more after an open brace, one less at a closing one", () => {
  const more = new RegExp(config.indentationRules.increaseIndentPattern);
  const less = new RegExp(config.indentationRules.decreaseIndentPattern);
  for (const line of ["plan {", "  state approach {", "calibration {   # sampled", "machine m(back = 15 mm) {"]) {
    assert.ok(more.test(line), line);
  }
  for (const line of ["  state climb { do climb_step() on done -> back }", "  do line_trace(edge=left)",
                      'param doc = 1 mm "a { in a string"']) {
    assert.ok(!more.test(line), line);
  }
  assert.ok(less.test("  }"));
  assert.ok(!less.test("  state s { }"));
});

test("the word pattern takes a name or a number, as the grammar's NAME and NUMBER", () => {
  const word = new RegExp(config.wordPattern, "g");
  assert.deepEqual("do line_trace(edge=left) until distance >= 30.5 mm".match(word),
                   ["do", "line_trace", "edge", "left", "until", "distance", "30.5", "mm"]);
});
