// The DOM helpers both pages use (report.js and campaign.js), inlined as a classic script before
// either, so that they are globals of the page.

// An element: el('p', { class: 'note', text: 'a' }, child, ...); 'class' sets the class name,
// 'text' the text content, any other key an attribute.
function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

// A <section> appended to the body, with a heading, an optional note and an optional id.
function section(title, note, id) {
  const s = el('section', id ? { id } : {}, el('h2', { text: title }));
  if (note) s.append(el('p', { class: 'note', text: note }));
  document.body.append(s);
  return s;
}
