// Whether the server has shown the tab titled `title`: the page's tabs are dynamic, so the
// server puts the tab's content in and replaces every other tab's with a hidden Spacer. Until
// then the browser may still show content the server has already taken out, and a click on
// it is lost.
(title) => {
  const hidden = (child) => child.type === "Spacer" && (child.tags || []).includes("hidden");
  for (const doc of window.Bokeh.documents) {
    for (const model of doc.all_models) {
      if (!Array.isArray(model.tabs)) continue;
      const index = model.tabs.findIndex((tab) => tab.title === title);
      if (index < 0) continue;
      return model.active === index && model.tabs.every((tab, i) => hidden(tab.child) === (i !== index));
    }
  }
  return false;
}
