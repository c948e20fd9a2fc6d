// ONNX Runtime peer: streams frames through OUT/frame.onnx at batch 1 on one thread, feeding the
// recurrent state back, as the estimator does. Checks the first outputs against PyTorch
// (reference.json) and prints "ort_us <median us per frame>" and "ort_max_abs_diff <value>".
// Usage: node ort_frame.js OUT_DIR HIDDEN [FRAMES]   (NODE_PATH must reach onnxruntime-node)
const ort = require('onnxruntime-node');
const fs = require('fs');
const path = require('path');

async function main() {
  const [dir, hiddenArg, framesArg] = process.argv.slice(2);
  const H = parseInt(hiddenArg, 10);
  const frames = parseInt(framesArg || '1000', 10);
  const session = await ort.InferenceSession.create(path.join(dir, 'frame.onnx'), {
    intraOpNumThreads: 1, interOpNumThreads: 1, executionMode: 'sequential', graphOptimizationLevel: 'all',
  });
  const ref = JSON.parse(fs.readFileSync(path.join(dir, 'reference.json')));
  const zeros = () => new ort.Tensor('float32', new Float32Array(H), [1, 1, H]);
  let state = { hp: zeros(), cp: zeros(), hr: zeros(), cr: zeros() };
  const step = async (x) => {
    const out = await session.run({ x: new ort.Tensor('float32', Float32Array.from(x), [1, 1, 30]), ...state });
    state = { hp: out.hp_out, cp: out.cp_out, hr: out.hr_out, cr: out.cr_out };
    return out;
  };
  let diff = 0;
  for (const r of ref) {
    const out = await step(r.x);
    r.pose.forEach((v, i) => { diff = Math.max(diff, Math.abs(v - out.pose.data[i])); });
    r.root.forEach((v, i) => { diff = Math.max(diff, Math.abs(v - out.root.data[i])); });
  }
  const times = [];
  for (let t = 0; t < frames; ++t) {
    const a = process.hrtime.bigint();
    await step(ref[t % ref.length].x);
    times.push(Number(process.hrtime.bigint() - a) / 1e3);
  }
  times.sort((a, b) => a - b);
  console.log(`ort_max_abs_diff ${diff.toExponential(2)}`);
  console.log(`ort_us ${times[Math.floor(times.length / 2)].toFixed(1)}`);
}

main().catch((e) => { console.error(e); process.exit(1); });
