/**
 * The etrobo-dsl extension: starts `etrobo-dsl lsp` (the language server of the
 * etrobo-dsl package) for .etr files and YAML strategies. Everything the editor shows
 * (findings, hover, completion, definitions, rename, fixes, formatting) comes from it.
 */
import * as vscode from "vscode";
import {
  LanguageClient,
  LanguageClientOptions,
  ServerOptions,
  TransportKind,
} from "vscode-languageclient/node";
import { documentSelector, notFoundMessage, resolveCommand } from "./server";

let client: LanguageClient | undefined;
let output: vscode.OutputChannel | undefined;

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
  const run = { command, args: ["lsp"], transport: TransportKind.stdio, options: { cwd: base } };
  const serverOptions: ServerOptions = { run, debug: run };
  const clientOptions: LanguageClientOptions = {
    documentSelector: documentSelector(config.get<string[]>("yaml.files")) as LanguageClientOptions["documentSelector"],
    outputChannel: output,
  };
  client = new LanguageClient("etroboDsl", "etrobo-dsl", serverOptions, clientOptions);
  try {
    await client.start();
  } catch (err) {
    void vscode.window.showErrorMessage(`etrobo-dsl: the language server did not start (${String(err)}); see the etrobo-dsl output.`);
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
