// Drive code-server in headless Chromium for tools/vscode_screenshot.sh:
// open FILE from the explorer, wait for the language server's squiggles, show the
// Problems panel, hover the primitive HOVER, save the page as OUT (a PNG).
// Usage: node vscode_screenshot.js URL FILE HOVER OUT   (CHROMIUM: the browser to run)
const { chromium } = require('playwright-core');

const [url, file, hover, out] = process.argv.slice(2);
if (!out) {
  console.error('usage: node vscode_screenshot.js URL FILE HOVER OUT');
  process.exit(2);
}

(async () => {
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    args: ['--no-sandbox'],
  });
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 760 } });
    await page.goto(url, { waitUntil: 'domcontentloaded', timeout: 60000 });
    await page.waitForSelector('.monaco-workbench', { timeout: 90000 });
    await page.waitForTimeout(4000);
    await page.locator('.explorer-folders-view .monaco-list-row', { hasText: file }).first().click();
    // the findings of `etrobo-dsl lsp` arrive as squiggles
    await page.waitForSelector('.squiggly-error', { timeout: 90000 });
    await page.waitForTimeout(2000);
    await page.keyboard.press('Control+Shift+M'); // the Problems panel
    await page.waitForTimeout(2000);
    // scroll the editor to the end of the file, where the plan is
    await page.locator('.view-line').first().click();
    await page.keyboard.press('Control+End');
    await page.waitForTimeout(1500);
    const line = page.locator('.view-line', { hasText: `do ${hover}` });
    await line.locator('span span', { hasText: hover }).first().hover();
    await page.waitForSelector('.monaco-hover:not(.hidden)', { timeout: 30000 });
    await page.waitForTimeout(2500);
    await page.screenshot({ path: out });
    const problems = await page.locator('.markers-panel .monaco-list-row').allInnerTexts();
    console.log(problems.map((row) => row.replace(/\s+/g, ' ').trim()).join('\n'));
  } finally {
    await browser.close();
  }
})().catch((err) => {
  console.error(`vscode_screenshot.js: ${err.message}`);
  process.exit(1);
});
