// rmpc report --campaign: draws a campaign's results (the JSON in #rmpc-data, made by
// runtime/report/src/campaign_report.cpp): the campaign, its statistics per family and
// controller, the distributions of the runs' figures per family (uPlot), and every run in a
// sortable, filterable table with the commands that replay it. Every number shown comes from
// the JSON; here they are only sorted, filtered and formatted.
(() => {
  const uPlot = window.uPlot;
  const data = JSON.parse(document.getElementById('rmpc-data').textContent);
  const colors = ['#1f66c2', '#e07b00', '#2a9d3a', '#d62728', '#9b37b5', '#8c564b', '#e377c2',
    '#17becf', '#bcbd22', '#5a3fd6'];
  const charts = [];

  const fmt = (v, digits) => (v === null || v === undefined || Number.isNaN(v) ? '—' : v.toFixed(digits));

  // ---- The campaign ---------------------------------------------------------------------------

  function header() {
    document.body.append(el('h1', { text: data.title }));
    const expected = (data.families.length * data.seeds + 1) * data.controllers.length;
    document.body.append(el('p', {
      class: 'note',
      text: `${data.families.length} families x ${data.seeds} seeds (from ${data.first_seed}) x ` +
        `${data.controllers.length} controllers (${data.controllers.join(', ')}), and a reference ` +
        `run per controller with no objects = ${expected} runs; ` +
        `${data.runs.length} stored in ${data.store_file}. Spec ${data.spec_file}, base scenario ` +
        `${data.base_file}, arm ${data.arm}.`,
    }));
    if (!data.same_build)
      document.body.append(el('p', {
        class: 'note warning',
        text: 'Another build of rmpc ran this campaign: the replay commands below may not reproduce the stored runs exactly.',
      }));
    const texts = el('div', { class: 'row' });
    for (const [label, text] of [[`spec (as stored): ${data.spec_file}`, data.spec_text],
      [`base scenario (as stored): ${data.base_file}`, data.base_text]])
      texts.append(el('details', {}, el('summary', { text: label }), el('pre', { class: 'source', text })));
    document.body.append(texts);
  }

  // ---- Statistics -----------------------------------------------------------------------------

  const spreadColumns = (key, label, digits) => ['median', 'p90', 'worst'].map((q) => ({
    label: `${label} ${q}`, value: (s) => (s[key] ? s[key][q] : null), digits,
  }));

  function statistics() {
    const s = section('Statistics per family and controller',
      'As rmpc campaign prints them. Collisions: runs in which the moving arm touched an object; ' +
      'p(coll) <= 95%: the exact (Clopper-Pearson) 95% upper bound on a run\'s probability of one; ' +
      'struck stopped: runs in which an object walked into the standing arm; completion (s) over the ' +
      'runs done; ratio: completion time over the baseline\'s (ssm, same family and seed, both done); ' +
      `lost: completion time less the same controller's reference run's (${data.reference_family}: the task with no objects); ` +
      `fast objects: runs with an object faster than the base scenario's ${fmt(data.assumed_max_speed, 2)} m/s; ` +
      'least clearance: the least whole-arm clearance (m), — when no object was present.');
    const columns = [
      { label: 'family', value: (r) => r.family },
      { label: 'controller', value: (r) => r.controller },
      { label: 'runs', value: (r) => r.runs },
      { label: 'collisions', value: (r) => r.collided },
      { label: 'p(coll) <= 95%', value: (r) => r.collision_upper, digits: 4 },
      { label: 'struck stopped', value: (r) => r.struck },
      ...spreadColumns('completion', 'completion', 2),
      ...spreadColumns('ratio', 'ratio', 3),
      ...spreadColumns('lost', 'lost (s)', 2),
      { label: 'fallbacks', value: (r) => r.fallbacks },
      { label: 'stops', value: (r) => r.stops },
      { label: 'not done', value: (r) => r.unfinished },
      { label: 'fast objects', value: (r) => r.beyond_assumed_speed },
      { label: 'least clearance', value: (r) => r.least_clearance, digits: 3 },
    ];
    const table = el('table', { class: 'summary', id: 'statistics' });
    table.append(el('tr', {}, ...columns.map((c) => el('th', { text: c.label }))));
    for (const r of data.statistics)
      table.append(el('tr', {}, ...columns.map((c) => {
        const v = c.value(r);
        return el('td', { class: typeof v === 'string' ? '' : 'value', text: typeof v === 'string' ? v : fmt(v, c.digits || 0) });
      })));
    s.append(el('div', { class: 'scroll' }, table));
  }

  function causes() {
    const s = section('Contacts, stops and fallbacks by cause',
      'As rmpc campaign prints them, summed over each family\'s runs. Collisions: runs with a ' +
      'collision of the moving arm, and its contact episodes; unavoidable: contacts no stop could ' +
      'avoid (the object inside the column about the base, or touching sooner after it could be ' +
      'seen than the sensor\'s delay and a sample); monitor interventions: commands the safety ' +
      'monitor slowed or replaced by a stop; faults injected and measurements the guard refused; runs not done that ' +
      'ended blocked at a station or in a protective stop (the rest ran out of time), and the blockages; ratio: the median ' +
      'completion time over the baseline\'s.');
    const columns = [
      { label: 'family', value: (r) => r.family },
      { label: 'controller', value: (r) => r.controller },
      { label: 'runs', value: (r) => r.runs },
      { label: 'collisions (runs)', value: (r) => r.collided },
      { label: 'collisions', value: (r) => r.collisions },
      { label: 'unavoidable', value: (r) => r.unavoidable },
      { label: 'struck stopped', value: (r) => r.struck },
      { label: 'monitor interventions', value: (r) => r.monitor_interventions },
      { label: 'stops: at base', value: (r) => r.stops_by.at_base },
      { label: 'critical', value: (r) => r.stops_by.critical },
      { label: 'object lost', value: (r) => r.stops_by.object_lost },
      { label: 'no valid measurement', value: (r) => r.stops_by.never_valid },
      { label: 'fallbacks: solve failed', value: (r) => r.fallbacks_by.failed },
      { label: 'over time', value: (r) => r.fallbacks_by.over_time },
      { label: 'over iterations', value: (r) => r.fallbacks_by.over_iterations },
      { label: 'injected', value: (r) => r.fallbacks_by.injected },
      { label: 'faults injected', value: (r) => r.faults_injected },
      { label: 'refused', value: (r) => r.measurements_rejected },
      { label: 'not done: blocked', value: (r) => r.ended_blocked },
      { label: 'stopped', value: (r) => r.ended_stopped },
      { label: 'blockages', value: (r) => r.blocks },
      { label: 'ratio median', value: (r) => (r.ratio ? r.ratio.median : null), digits: 3 },
    ];
    const table = el('table', { class: 'summary', id: 'causes' });
    table.append(el('tr', {}, ...columns.map((c) => el('th', { text: c.label }))));
    for (const r of data.statistics)
      table.append(el('tr', {}, ...columns.map((c) => {
        const v = c.value(r);
        return el('td', { class: typeof v === 'string' ? '' : 'value', text: typeof v === 'string' ? v : fmt(v, c.digits || 0) });
      })));
    s.append(el('div', { class: 'scroll' }, table));
  }

  // ---- Distributions --------------------------------------------------------------------------

  // Each family's values sorted, at x = (i + 0.5) / n: the fraction of its runs at or below.
  function quantileChart(parent, title, yLabel, pick, controller) {
    const tables = [], series = [];
    data.families.forEach((family, fi) => {
      const v = data.runs.filter((r) => r.family === family && r.controller === controller)
        .map(pick).filter((x) => x !== null && Number.isFinite(x)).sort((a, b) => a - b);
      if (!v.length) return;
      tables.push([v.map((_, i) => (i + 0.5) / v.length), v]);
      series.push({ label: family, stroke: colors[fi % colors.length], width: 1.5, spanGaps: true,
        points: { show: true, size: 6, fill: colors[fi % colors.length] },
        value: (u, y) => fmt(y, 3) });
    });
    if (!series.length) {
      parent.append(el('p', { class: 'note', text: `${title}: no run has a value` }));
      return;
    }
    const joined = tables.length === 1 ? tables[0] : uPlot.join(tables);
    charts.push(new uPlot({
      title, width: Math.min(610, document.body.clientWidth - 32), height: 260,
      scales: { x: { time: false, range: [0, 1] } },
      axes: [{ label: 'fraction of the family\'s runs' }, { label: yLabel, size: 60 }],
      series: [{ label: 'fraction', value: (u, x) => fmt(x, 2) }, ...series],
      legend: { live: true },
    }, joined, parent));
  }

  function distributions() {
    const s = section('Distributions per family',
      'Each family\'s runs sorted by the figure: a point per run, at the fraction of the family\'s runs with that value or less.');
    const row = el('div', { class: 'row' });
    s.append(row);
    const solving = data.controllers.filter((c) => data.runs.some((r) => r.controller === c && r.solves > 0));
    for (const c of data.controllers.filter((x) => x !== 'ssm'))
      quantileChart(row, `${c}: completion time / the baseline's`, 'ratio', (r) => r.ratio, c);
    for (const c of data.controllers)
      quantileChart(row, `${c}: least whole-arm clearance`, 'clearance (m)', (r) => r.min_clearance, c);
    for (const c of solving) {
      quantileChart(row, `${c}: solve iterations, p99 of the run`, 'iterations', (r) => r.iterations_p99, c);
      quantileChart(row, `${c}: solve iterations, max of the run`, 'iterations', (r) => r.iterations_max, c);
    }
  }

  // ---- Runs -----------------------------------------------------------------------------------

  const runColumns = [
    { key: 'family', label: 'family', text: true },
    { key: 'seed', label: 'seed', text: true, numeric: true },
    { key: 'controller', label: 'controller', text: true },
    { key: 'objects', label: 'objects' },
    { key: 'fastest', label: 'fastest (m/s)', digits: 2 },
    { key: 'done', label: 'done' },
    { key: 'completion_time', label: 'completion (s)', digits: 2 },
    { key: 'ratio', label: 'ratio', digits: 3 },
    { key: 'min_clearance', label: 'least clearance (m)', digits: 3 },
    { key: 'collisions', label: 'collisions' },
    { key: 'struck_while_stopped', label: 'struck stopped' },
    { key: 'unavoidable_contacts', label: 'unavoidable' },
    { key: 'monitor_interventions', label: 'monitor interventions' },
    { key: 'faults_injected', label: 'faults' },
    { key: 'stops', label: 'stops' },
    { key: 'time_stopped', label: 'stopped (s)', digits: 1 },
    { key: 'time_rmpc', label: 'RMPC (s)', digits: 1 },
    { key: 'fallbacks', label: 'fallbacks' },
    { key: 'iterations_p99', label: 'iter p99' },
    { key: 'iterations_max', label: 'iter max' },
    { key: 'wall_time', label: 'wall (s)', digits: 2 },
  ];

  function runsTable() {
    const s = section('Runs',
      'Every stored run. Click a heading to sort; the filter keeps the runs whose family, seed or ' +
      'controller contain its text. Each run\'s replay: rmpc simulate draws the same scenario as the ' +
      'campaign did and runs it again (bit for bit with the same build), then rmpc report makes its run report.');
    const filter = el('input', { type: 'search', id: 'runs-filter', placeholder: 'filter: family, seed or controller' });
    const family = el('select', { id: 'runs-family' }, el('option', { value: '', text: 'all families' }),
      ...[data.reference_family, ...data.families].map((f) => el('option', { value: f, text: f })));
    const controller = el('select', { id: 'runs-controller' }, el('option', { value: '', text: 'all controllers' }),
      ...data.controllers.map((c) => el('option', { value: c, text: c })));
    const count = el('span', { id: 'runs-count' });
    s.append(el('div', { class: 'replay-controls' }, filter, family, controller, count));
    const table = el('table', { class: 'summary runs', id: 'runs' });
    const head = el('tr');
    const body = el('tbody');
    table.append(el('thead', {}, head), body);
    s.append(el('div', { class: 'scroll' }, table));
    let sortKey = null, sortDir = 1;
    runColumns.forEach((c) => {
      const th = el('th', { text: c.label, class: 'sortable', 'data-key': c.key });
      th.addEventListener('click', () => {
        sortDir = sortKey === c.key ? -sortDir : 1;
        sortKey = c.key;
        draw();
      });
      head.append(th);
    });
    head.append(el('th', { text: 'replay' }));

    const rows = data.runs.map((r) => {
      const tr = el('tr', {}, ...runColumns.map((c) => el('td', {
        class: c.text ? '' : 'value', text: c.text ? String(r[c.key]) : fmt(r[c.key], c.digits || 0),
      })), el('td', {}, el('code', { class: 'replay', text: r.simulate }), el('br'),
        el('code', { class: 'replay', text: r.report })));
      if (r.collisions > 0) tr.className = 'collision';
      return { run: r, tr };
    });
    const sortValue = (r, c) => {
      if (c.numeric) return BigInt(r[c.key]);
      const v = r[c.key];
      return v === null ? (sortDir > 0 ? Infinity : -Infinity) : v;
    };
    function draw() {
      const text = filter.value.trim().toLowerCase();
      let shown = rows.filter(({ run }) => (!family.value || run.family === family.value) &&
        (!controller.value || run.controller === controller.value) &&
        (!text || `${run.family} ${run.seed} ${run.controller}`.toLowerCase().includes(text)));
      if (sortKey) {
        const c = runColumns.find((x) => x.key === sortKey);
        shown = [...shown].sort((a, b) => {
          const x = sortValue(a.run, c), y = sortValue(b.run, c);
          return (x < y ? -1 : x > y ? 1 : 0) * sortDir;
        });
      }
      for (const th of head.querySelectorAll('th.sortable'))
        th.textContent = runColumns.find((x) => x.key === th.dataset.key).label +
          (th.dataset.key === sortKey ? (sortDir > 0 ? ' ▲' : ' ▼') : '');
      body.replaceChildren(...shown.map((x) => x.tr));
      count.textContent = `${shown.length} of ${rows.length} runs`;
    }
    for (const input of [filter, family, controller]) input.addEventListener('input', draw);
    draw();
  }

  header();
  statistics();
  causes();
  distributions();
  runsTable();
  window.rmpcReport = { charts: () => charts.length, ready: true };
})();
