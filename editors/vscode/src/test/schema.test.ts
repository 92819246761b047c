/**
 * The yamlValidation contribution, checked with the YAML extension's own language
 * service (yaml-language-server, what redhat.vscode-yaml runs): the shipped schema,
 * under package.json's fileMatch, passes the seed strategy and flags a wrong key, and
 * leaves a requirements file alone.
 */
import { strict as assert } from "assert";
import * as fs from "fs";
import * as path from "path";
import { test } from "node:test";
import { TextDocument } from "vscode-languageserver-textdocument";
import { getLanguageService } from "yaml-language-server";

const root = path.join(__dirname, "..", "..");
const repo = path.join(root, "..", "..");
const contribution = JSON.parse(fs.readFileSync(path.join(root, "package.json"), "utf8"))
  .contributes.yamlValidation[0];
const schema = JSON.parse(fs.readFileSync(path.join(root, contribution.url), "utf8"));

function service() {
  const ls = getLanguageService({
    schemaRequestService: async () => JSON.stringify(schema),
    workspaceContext: { resolveRelativePath: (relative: string) => relative },
  });
  ls.configure({
    validate: true,
    schemas: [{ uri: "file:///strategy.schema.json", fileMatch: contribution.fileMatch, schema }],
  });
  return ls;
}

let version = 0; // the service caches a parsed document by uri and version

async function problems(name: string, text: string): Promise<string[]> {
  version += 1;
  const doc = TextDocument.create(`file:///work/strategies/${name}`, "yaml", version, text);
  const found = await service().doValidation(doc, false);
  return found.map((d) => `${d.range.start.line + 1}: ${d.message}`);
}

const seed = fs.readFileSync(path.join(repo, "strategies", "r_course.yaml"), "utf8");

test("the seed strategy, named *.strategy.yaml, validates clean", async () => {
  assert.deepEqual(await problems("r_course.strategy.yaml", seed), []);
  assert.deepEqual(await problems("r_course.strategy.yml", seed), []);
});

test("a misspelt key in a *.strategy.yaml file is flagged on its line", async () => {
  const bad = seed.replace(/^robot: (.*)$/m, "robot: $1\nrobto: typo");
  const line = bad.split("\n").findIndex((l) => l.startsWith("robto:")) + 1;
  assert.deepEqual(await problems("r_course.strategy.yaml", bad), [`${line}: Property robto is not allowed.`]);
});

test("other YAML files get no strategy schema", async () => {
  const bad = seed.replace(/^robot: (.*)$/m, "robot: $1\nrobto: typo");
  assert.deepEqual(await problems("r_course.yaml", bad), []);
  const reqs = fs.readFileSync(path.join(repo, "strategies", "requirements.yaml"), "utf8");
  assert.deepEqual(await problems("requirements.yaml", reqs), []);
});
