// Opens a threefold HTML report in headless Chromium (Debian's, driven by playwright-core from
// host/report/web/node_modules) and fails on any console error or page error, on a chart that
// Chart.js did not draw, or on a section or graph that is missing. Keeps a full-page screenshot.
//
// node check_report.mjs REPORT.html SCREENSHOT.png [--sections a,b,...] [--graphs N]
//   [--min-charts N] [--wait-for-edges N] [--images N]
// Exit status: 0 when everything asked for rendered, 1 otherwise (each failure printed).
import { createRequire } from "node:module";
import path from "node:path";
import url from "node:url";

const here = path.dirname(url.fileURLToPath(import.meta.url));
const web = path.resolve(here, "../../host/report/web");
const { chromium } = createRequire(path.join(web, "package.json"))("playwright-core");

const [report, screenshot, ...rest] = process.argv.slice(2);
if (!report || !screenshot) {
  console.error("usage: node check_report.mjs REPORT.html SCREENSHOT.png [--sections a,b] [--graphs N] " +
                "[--min-charts N] [--wait-for-edges N] [--images N]");
  process.exit(2);
}
const option = (name, fallback) => {
  const at = rest.indexOf(name);
  return at >= 0 ? rest[at + 1] : fallback;
};
const sections = option("--sections", "summary").split(",").filter(Boolean);
const graphs = Number(option("--graphs", "0"));
const minCharts = Number(option("--min-charts", "0"));
const waitForEdges = Number(option("--wait-for-edges", "0"));
const images = Number(option("--images", "0"));

const failures = [];
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
});
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  page.on("console", message => {
    if (message.type() === "error") failures.push("console error: " + message.text());
  });
  page.on("pageerror", error => failures.push("page error: " + error.message));
  // Offline: a report that reaches for the network is broken.
  await page.route(/^(?!file:|data:|about:)/, route => {
    failures.push("network request: " + route.request().url());
    route.abort();
  });
  await page.goto(url.pathToFileURL(path.resolve(report)).href, { waitUntil: "load" });
  await page.waitForFunction(() => window.threefoldReport && window.threefoldReport.ready, null,
                             { timeout: 20000 }).catch(() => failures.push("the report never said it was ready"));
  const found = await page.evaluate(() => {
    const canvases = [...document.querySelectorAll("canvas[data-chart]")];
    const drawn = canvases.filter(canvas => {
      const chart = window.Chart && window.Chart.getChart(canvas);
      if (!chart || canvas.width === 0 || canvas.height === 0) return false;
      const pixels = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
      for (let i = 3; i < pixels.length; i += 4) if (pixels[i] !== 0) return true;  // something painted
      return false;
    });
    return {
      sections: window.threefoldReport ? window.threefoldReport.sections : [],
      charts: canvases.length,
      drawn: drawn.length,
      undrawn: canvases.filter(c => !drawn.includes(c)).map(c => c.dataset.chart),
      graphs: document.querySelectorAll("#channels .graph svg").length,
      graphNodes: document.querySelectorAll("#channels .graph svg g.node").length,
      waitForEdges: document.querySelectorAll("#channels .graph svg g.edge.wait-for").length,
      images: [...document.querySelectorAll(".images img")].filter(i => i.complete && i.naturalWidth > 0).length,
    };
  });
  for (const s of sections)
    if (!found.sections.includes(s)) failures.push(`section ${s} missing (has ${found.sections.join(", ")})`);
  if (found.charts < minCharts) failures.push(`${found.charts} charts, expected at least ${minCharts}`);
  for (const title of found.undrawn) failures.push(`chart not drawn: ${title}`);
  if (found.graphs < graphs) failures.push(`${found.graphs} channel graphs drawn, expected ${graphs}`);
  if (graphs > 0 && found.graphNodes === 0) failures.push("the channel graph has no nodes");
  if (found.waitForEdges < waitForEdges)
    failures.push(`${found.waitForEdges} wait-for edges drawn in red, expected at least ${waitForEdges}`);
  if (found.images < images) failures.push(`${found.images} images shown, expected ${images}`);
  await page.screenshot({ path: screenshot, fullPage: true });
  console.log(`${path.basename(report)}: sections ${found.sections.join(", ")}; ${found.drawn}/${found.charts} charts ` +
              `drawn; ${found.graphs} graph(s), ${found.graphNodes} nodes, ${found.waitForEdges} wait-for edges; ` +
              `${found.images} images; screenshot ${screenshot}`);
} finally {
  await browser.close();
}
for (const f of failures) console.error("FAIL: " + f);
process.exit(failures.length ? 1 : 0);
