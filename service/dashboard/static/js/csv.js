// RFC 4180 CSV (quoted fields, doubled quotes, CRLF or LF) into a header and rows of strings.

export function parseCSV(text) {
  const rows = [];
  let row = [];
  let field = "";
  let quoted = false;
  for (let i = 0; i < text.length; i++) {
    const c = text[i];
    if (quoted) {
      if (c === '"' && text[i + 1] === '"') {
        field += '"';
        i++;
      } else if (c === '"') quoted = false;
      else field += c;
    } else if (c === '"') quoted = true;
    else if (c === ",") {
      row.push(field);
      field = "";
    } else if (c === "\n" || c === "\r") {
      if (c === "\r" && text[i + 1] === "\n") i++;
      row.push(field);
      rows.push(row);
      row = [];
      field = "";
    } else field += c;
  }
  if (field !== "" || row.length) {
    row.push(field);
    rows.push(row);
  }
  const [header = [], ...body] = rows.filter((r) => r.length > 1 || r[0] !== "");
  return { header, rows: body };
}

// Columns whose every non-empty value is a finite number.
export function numericColumns(header, rows) {
  return header.filter((_, k) => {
    let seen = 0;
    for (const r of rows) {
      const v = r[k];
      if (v === undefined || v === "") continue;
      if (!Number.isFinite(Number(v))) return false;
      seen++;
    }
    return seen > 0;
  });
}
