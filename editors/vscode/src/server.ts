/**
 * Where the `etrobo-dsl` command is: pure functions, no `vscode` import, so that the
 * unit tests run under plain node.
 */
import { spawn } from "child_process";
import * as fs from "fs";
import * as path from "path";

export const DEFAULT_COMMAND = "etrobo-dsl";
export const INSTALL_HINT = "pip install 'etrobo-dsl[lsp]'";

function isExecutable(file: string): boolean {
  try {
    if (!fs.statSync(file).isFile()) {
      return false;
    }
    if (process.platform !== "win32") {
      fs.accessSync(file, fs.constants.X_OK);
    }
    return true;
  } catch {
    return false;
  }
}

/**
 * The executable the setting names, or undefined when there is none.
 *
 * A bare name (`etrobo-dsl`) is looked up on `PATH` (with `PATHEXT` on Windows); a path
 * with a separator is taken as it is, relative to `base` (the first workspace folder)
 * when it is not absolute. `~/` is the home directory.
 */
export function resolveCommand(
  setting: string | undefined,
  env: NodeJS.ProcessEnv = process.env,
  base?: string,
): string | undefined {
  let command = (setting ?? "").trim() || DEFAULT_COMMAND;
  if (command.startsWith("~/") && env.HOME) {
    command = path.join(env.HOME, command.slice(2));
  }
  const exts = process.platform === "win32"
    ? ["", ...(env.PATHEXT ?? ".EXE;.CMD;.BAT").split(";").filter(Boolean)]
    : [""];
  if (command.includes("/") || command.includes(path.sep)) {
    const full = path.isAbsolute(command) ? command : path.resolve(base ?? process.cwd(), command);
    return exts.map((e) => full + e).find(isExecutable);
  }
  for (const dir of (env.PATH ?? "").split(path.delimiter)) {
    if (!dir) {
      continue;
    }
    const found = exts.map((e) => path.join(dir, command + e)).find(isExecutable);
    if (found) {
      return found;
    }
  }
  return undefined;
}

/** The message shown when the command cannot be found. */
export function notFoundMessage(setting: string | undefined): string {
  const shown = (setting ?? "").trim() || DEFAULT_COMMAND;
  return `etrobo-dsl: the language server command '${shown}' was not found ` +
    `(setting etroboDsl.server.path). Install it with ${INSTALL_HINT} ` +
    "or set etroboDsl.server.path to the etrobo-dsl of your virtual environment.";
}

/** The document selector: every .etr file, and the YAML files that are strategies. */
export function documentSelector(yamlPatterns: readonly string[] | undefined): object[] {
  const selector: object[] = [
    { scheme: "file", language: "etr" },
    { scheme: "untitled", language: "etr" },
  ];
  for (const pattern of yamlPatterns ?? []) {
    if (typeof pattern === "string" && pattern.trim()) {
      selector.push({ scheme: "file", language: "yaml", pattern: pattern.trim() });
    }
  }
  return selector;
}

/** The message shown when the server stops for good, from the end of what it wrote
 * to stderr (for example that the `[lsp]` extra is missing, with its hint). */
export function stoppedMessage(stderrTail: string): string {
  let lines = stderrTail.split(/\r?\n/).map((l) => l.trim()).filter(Boolean);
  const own = lines.map((l) => l.startsWith("etrobo-dsl:")).lastIndexOf(true);
  lines = (own >= 0 ? lines.slice(own) : lines).slice(-3);
  const said = lines.length ? `: ${lines.join(" ").replace(/^etrobo-dsl: /, "")}` : "";
  return `etrobo-dsl: the language server stopped${said}. See Output › etrobo-dsl; ` +
    "the command etrobo-dsl: Restart the language server starts it again.";
}

/**
 * Start `COMMAND lsp` once with its stdin closed: a working server sees the end of its
 * input and exits 0 at once; one that cannot run (the `[lsp]` extra is missing) exits
 * 2 and says why on stderr. A server still running after `timeoutMs` counts as working.
 */
export function checkServer(command: string, cwd: string | undefined, timeoutMs = 15_000):
    Promise<{ code: number | null; stderr: string }> {
  return new Promise((resolve) => {
    let stderr = "";
    const child = spawn(command, ["lsp"], { cwd, stdio: ["ignore", "ignore", "pipe"] });
    const timer = setTimeout(() => {
      child.kill();
      resolve({ code: 0, stderr });
    }, timeoutMs);
    child.stderr.on("data", (chunk: Buffer) => {
      stderr = (stderr + chunk.toString()).slice(-2000);
    });
    child.on("error", (err) => {
      clearTimeout(timer);
      resolve({ code: null, stderr: String(err) });
    });
    child.on("close", (code) => {
      clearTimeout(timer);
      resolve({ code, stderr });
    });
  });
}
