// What the page currently shows, read from BokehJS: a fingerprint of every data
// source, and the gauge's readout (the Dial's label source holds its name, value and bounds).
() => {
  const sums = [];
  let gauge = null;
  for (const doc of window.Bokeh.documents) {
    for (const model of doc.all_models) {
      const data = model.data;
      if (!data || typeof data !== "object" || typeof model.get_length !== "function") continue;
      if (model.name === "label_source") gauge = data.text[1];
      for (const [column, values] of Object.entries(data)) {
        if (!values || typeof values.length !== "number") continue;
        let sum = 0;
        for (const value of values) if (typeof value === "number" && Number.isFinite(value)) sum += value;
        sums.push(`${model.id}:${column}:${values.length}:${sum.toPrecision(12)}`);
      }
    }
  }
  return { fingerprint: sums.sort().join("|"), gauge };
}
