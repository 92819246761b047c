/**
 * The etrobo-dsl extension: starts `etrobo-dsl lsp` (the language server of the
 * etrobo-dsl package) for .etr files and YAML strategies. Everything the editor shows
 * (findings, hover, completion, definitions, rename, fixes, formatting) comes from it.
 */
import { spawn } from "child_process";
import * as vscode from "vscode";
import {
  CloseAction,
  ErrorAction,
  LanguageClient,
  LanguageClientOptions,
  ServerOptions,
} from "vscode-languageclient/node";
import { checkServer, documentSelector, notFoundMessage, resolveCommand, stoppedMessage } from "./server";

/** restarts allowed within RESTART_WINDOW_MS before the server is left stopped */
const MAX_RESTARTS = 3;
const RESTART_WINDOW_MS = 180_000;

let client: LanguageClient | undefined;
let output: vscode.OutputChannel | undefined;

async function reportStopped(stderrTail: string): Promise<void> {
  const show = "Show Output";
  if ((await vscode.window.showErrorMessage(stoppedMessage(stderrTail), show)) === show) {
    output?.show(true);
  }
}

async function start(): Promise<void> {
  const config = vscode.workspace.getConfiguration("etroboDsl");
  const setting = config.get<string>("server.path");
  const base = vscode.workspace.workspaceFolders?.[0]?.uri.fsPath;
  const command = resolveCommand(setting, process.env, base);
  if (!command) {
    const open = "Open Settings";
    const choice = await vscode.window.showErrorMessage(notFoundMessage(setting), open);
    if (choice === open) {
      await vscode.commands.executeCommand("workbench.action.openSettings", "etroboDsl.server.path");
    }
    return;
  }
  output ??= vscode.window.createOutputChannel("etrobo-dsl");
  output.appendLine(`starting ${command} lsp`);
  const channel = output;
  const check = await checkServer(command, base);
  if (check.code !== 0) {  // cannot run at all: one clear message, no restart loop
    channel.append(check.stderr);
    await reportStopped(check.stderr);
    return;
  }
  let stderrTail = "";
  let reported = false;
  const restarts: number[] = [];
  // spawned here so that what the server writes to stderr (its logging, or why it
  // cannot run) reaches the output channel and the message below
  const serverOptions: ServerOptions = async () => {
    const child = spawn(command, ["lsp"], { cwd: base, env: process.env });
    child.stderr.on("data", (chunk: Buffer) => {
      const text = chunk.toString();
      channel.append(text);
      stderrTail = (stderrTail + text).slice(-2000);
    });
    return child;
  };
  const stopped = (): void => {
    if (!reported) {
      reported = true;
      void reportStopped(stderrTail);
    }
  };
  const clientOptions: LanguageClientOptions = {
    documentSelector: documentSelector(config.get<string[]>("yaml.files")) as LanguageClientOptions["documentSelector"],
    outputChannel: output,
    errorHandler: {
      error: () => ({ action: ErrorAction.Continue }),
      closed: () => {
        const now = Date.now();
        restarts.push(now);
        while (restarts.length && now - restarts[0] > RESTART_WINDOW_MS) {
          restarts.shift();
        }
        if (restarts.length <= MAX_RESTARTS) {
          return { action: CloseAction.Restart, handled: true };
        }
        stopped();
        return { action: CloseAction.DoNotRestart, handled: true };
      },
    },
  };
  client = new LanguageClient("etroboDsl", "etrobo-dsl", serverOptions, clientOptions);
  try {
    await client.start();
  } catch {
    stopped();
  }
}

async function stop(): Promise<void> {
  const running = client;
  client = undefined;
  if (running) {
    await running.stop();
  }
}

export async function activate(context: vscode.ExtensionContext): Promise<void> {
  context.subscriptions.push(
    vscode.commands.registerCommand("etroboDsl.restartServer", async () => {
      await stop();
      await start();
    }),
    vscode.workspace.onDidChangeConfiguration(async (event) => {
      if (event.affectsConfiguration("etroboDsl")) {
        await stop();
        await start();
      }
    }),
  );
  await start();
}

export function deactivate(): Promise<void> {
  return stop();
}
