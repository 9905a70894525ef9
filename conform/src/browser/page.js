// phongkit's browser backend page (conform/src/browser/page.js), served by `phongkit` on
// 127.0.0.1. It takes jobs from GET /job: "compile" (a WGSL module on Tint and the
// pipelines built from it: its compilation messages and pipeline errors) and "run" (the
// conformance kernel on a batch from GET /job/ID/data); it posts each job's answer to
// /job/ID/result, or its failure to /job/ID/error. The WebGPU work is webgpu.js's.

import { compile, message, open, runKernel } from '/webgpu.js';

const post = (path, body, type = 'application/json') =>
  fetch(path, { method: 'POST', body, headers: { 'content-type': type } });
const status = (text) => { document.getElementById('status').textContent = text; };

// The conformance kernel on one batch; the results as raw bytes.
async function run(device, job, kernels) {
  const pipeline = kernels.get(job.kernel);
  if (!pipeline) throw new Error(`kernel ${job.kernel} was not compiled on this page`);
  const data = await (await fetch(`/job/${job.id}/data`)).arrayBuffer();
  return runKernel(device, pipeline, data, job.sizes, job.cases);
}

async function main() {
  let opened;
  try {
    opened = await open((text) => post('/event', text, 'text/plain'));
  } catch (e) {
    await post('/hello', JSON.stringify({ error: message(e) }));
    status(`no WebGPU: ${message(e)}`);
    return;
  }
  const { device, hello } = opened;
  await post('/hello', JSON.stringify(hello));
  status('ready');
  const kernels = new Map();
  for (;;) {
    const job = await (await fetch('/job')).json();
    if (job.kind === 'idle') continue;
    status(`job ${job.id}: ${job.kind}`);
    try {
      if (job.kind === 'compile') {
        await post(`/job/${job.id}/result`, await compile(device, job, kernels));
      } else if (job.kind === 'run') {
        await post(`/job/${job.id}/result`, await run(device, job, kernels), 'application/octet-stream');
      } else {
        throw new Error(`unknown job kind ${job.kind}`);
      }
    } catch (e) {
      await post(`/job/${job.id}/error`, message(e), 'text/plain');
    }
  }
}

main();
