// What the page currently shows, read from BokehJS: a fingerprint of every plotted
// data source, and the value on the σ_ε gauge (an ECharts model holding its option dict).
() => {
  const sums = [];
  let gauge = null;
  for (const doc of window.Bokeh.documents) {
    for (const model of doc.all_models) {
      const data = model.data;
      if (!data || typeof data !== "object") continue;
      const series = data.series && data.series[0];
      if (series && series.type === "gauge") {
        gauge = series.data[0].value;
        continue;
      }
      if (typeof model.get_length !== "function") continue;  // not a data source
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
