// The timeline page's CSS and script. Positions on the time axis are percentages of the whole axis
// (#tl's data-end); zoom and pan change two CSS variables on #tl (--z, the zoom factor, and --off,
// the view's start in view widths), so a view change is one style write however many rows there are.
#include "timeline_page_assets.h"

namespace cramq::report {

const char* const kTimelinePageStyle = R"CSS(
* { box-sizing: border-box; }
body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 12px; color: #222; font-size: 12px; }
h1 { font-size: 19px; margin: 0 0 4px 0; } h2 { font-size: 15px; margin: 18px 0 6px 0; }
.meta { color: #555; margin-bottom: 6px; overflow-wrap: anywhere; }
.integrity { border: 2px dashed #8e44ad; background: #f6eefa; padding: 6px 10px; margin: 6px 0; }
#tl { --label: min(36%, 440px); --z: 1; --off: 0; width: 100%; }
#sticky { position: sticky; top: 0; z-index: 5; background: #fff; border-bottom: 1px solid #bbb; }
#toolbar { padding: 4px 0; display: flex; flex-wrap: wrap; gap: 4px; align-items: center; }
#toolbar button { font-size: 12px; padding: 1px 8px; }
#view-range { margin-left: 8px; font-variant-numeric: tabular-nums; }
.hint { color: #777; margin-left: 8px; }
.legend { color: #333; padding: 2px 0 4px 0; }
.legend > span { margin-left: 10px; } .legend .sw { display: inline-block; width: 14px; height: 9px; margin-right: 3px; }
.row { display: flex; height: 18px; align-items: stretch; }
.row[hidden] { display: none !important; }
.label { flex: 0 0 var(--label); width: var(--label); white-space: nowrap; overflow: hidden;
         text-overflow: ellipsis; line-height: 18px; padding-right: 6px; cursor: default; }
.label .goal { color: #555; } .label .kids { color: #888; display: none; }
.row[data-open="0"] .label .kids { display: inline; }
.tog, .tog-none { display: inline-block; width: 14px; text-align: center; cursor: pointer; color: #444; }
.tog::before { content: "\25BE"; } .row[data-open="0"] .tog::before { content: "\25B8"; }
.track { flex: 1 1 auto; min-width: 0; position: relative; overflow: hidden; }
.lane { position: relative; height: 100%; width: calc(var(--z) * 100%); margin-left: calc(var(--off) * -100%); }
#tasks .row:hover, #occasions .row:hover { background: #f3f6fa; }
.bar, .obar { position: absolute; top: 3px; height: 12px; min-width: 1px; border-radius: 2px; }
.obar { background: #4682b4; opacity: .8; }
.o-Done { background: #2e8b57; } .o-Failed { background: #d62728; } .o-Evaporated { background: #9e9e9e; }
.o-unknown { background: #f0a030; }
.bar.open-end { background-image: repeating-linear-gradient(135deg, rgba(255,255,255,.55) 0 4px, transparent 4px 8px);
                border-right: 3px dotted #8e44ad; }
.fmark, .rmark, .retry, .dmark { position: absolute; top: 0; transform: translateX(-50%); line-height: 18px;
                                 font-size: 13px; cursor: pointer; z-index: 2; }
.fmark.fatal { color: #6b0000; font-size: 15px; text-shadow: 0 0 2px #fff, 0 0 3px #fff; }
.fmark.recovered { color: #ff8c00; text-shadow: 0 0 2px #000; }
.fmark.unresolved { color: #8e44ad; text-shadow: 0 0 2px #fff; }
.rmark { font-size: 10px; color: #6b0000; } .rmark.recovered { color: #b35c00; }
.retry { color: #0b6b2f; font-weight: bold; font-size: 14px; text-shadow: 0 0 2px #fff; }
.dmark { color: #1f4e9e; font-size: 12px; } .dmark.accepted { color: #8aa0c8; }
.fmark-l.fatal { color: #6b0000; } .fmark-l.recovered { color: #ff8c00; } .rmark-l { color: #6b0000; }
.retry-l { color: #0b6b2f; font-weight: bold; } .dmark-l { color: #1f4e9e; }
.row.on-route { background: #fde2e2 !important; } .row.on-route .label { font-weight: bold; }
.row.retry-row { background: #dff3e4 !important; } .row.handler { background: #fff4d6 !important; }
.row.evidence { background: #dde8fb !important; } .row.evidence .label { font-weight: bold; }
.row.anchored { outline: 2px solid #1f4e9e; outline-offset: -2px; } a.to-bar { margin-left: 6px; font-size: 11px; }
.fmark.evidence { outline: 2px solid #1f4e9e; }
.row.section { height: 26px; border-top: 1px solid #bbb; margin-top: 6px; }
.row.section .label { font-weight: bold; line-height: 26px; }
.row.more .label { color: #777; }
.lane-findings { background: #f4f7fd; }
#axis { height: 20px; border-top: 1px solid #ddd; } #axis .label { color: #555; line-height: 20px; }
#axis-track { cursor: zoom-in; }
.tick { position: absolute; top: 2px; transform: translateX(-50%); color: #444; white-space: nowrap;
        font-variant-numeric: tabular-nums; }
.tick::before { content: ""; position: absolute; left: 50%; top: 13px; height: 5px; border-left: 1px solid #888; }
#body { position: relative; }
#grid { position: absolute; top: 0; bottom: 0; left: var(--label); right: 0; pointer-events: none; z-index: 0; overflow: hidden; }
.gridline { position: absolute; top: 0; bottom: 0; border-left: 1px solid #ececec; }
.logend { position: absolute; top: 0; bottom: 0; border-left: 2px dashed #8e44ad; z-index: 3; }
.evtime { position: absolute; top: 0; bottom: 0; border-left: 2px solid rgba(31,78,158,.6); z-index: 3; }
#cursor { position: absolute; top: 0; bottom: 0; border-left: 1px solid #c0392b; display: none; z-index: 4; }
#tasks .track, #occasions .track { cursor: grab; }
#tip { position: fixed; display: none; background: #fffff0; border: 1px solid #999; padding: 6px 8px; z-index: 10;
       white-space: pre-wrap; max-width: min(640px, 90vw); font-size: 12px; pointer-events: none;
       box-shadow: 2px 2px 6px rgba(0,0,0,.2); overflow-wrap: anywhere; }
#detail { position: fixed; left: 12px; right: 12px; bottom: 8px; max-height: 30vh; overflow: auto; z-index: 8;
          background: #fff; border: 1px solid #888; box-shadow: 0 -2px 8px rgba(0,0,0,.2); padding: 4px 10px; }
#detail[hidden] { display: none; } #detail pre { margin: 4px 0; white-space: pre-wrap; }
#detail-close { float: right; }
table.checks { border-collapse: collapse; width: 100%; table-layout: fixed; }
table.checks td, table.checks th { border: 1px solid #ccc; padding: 4px 8px; text-align: left; vertical-align: top;
                                   overflow-wrap: anywhere; }
table.checks th:nth-child(1) { width: 22%; } table.checks th:nth-child(2) { width: 8%; }
table.checks ul { margin: 0; padding-left: 16px; }
.finding { cursor: pointer; } .finding:hover .ftext { text-decoration: underline; }
.finding.selected .ftext { background: #dde8fb; } .finding.accepted { color: #777; }
.finding pre { white-space: pre-wrap; font-size: 11px; }
.pass { color: #2e8b57; font-weight: bold; } .fail { color: #d62728; font-weight: bold; }
#map-box svg.map { width: 100%; max-width: 560px; height: auto; display: block; }
.path-failure.fatal path { stroke: #6b0000; } .path-failure.recovered path { stroke: #ff8c00; }
.path-failure.unresolved path { stroke: #8e44ad; }
#render-check, #js-errors, #selftest { display: none; }
)CSS";

const char* const kTimelinePageScript = R"JS(
(function () {
  'use strict';
  var errors = document.getElementById('js-errors');
  function report(m) { errors.textContent += m + '\n'; }
  window.addEventListener('error', function (e) { report('error: ' + e.message); });
  var consoleError = console.error;
  console.error = function () { report('console.error: ' + Array.prototype.join.call(arguments, ' '));
                                consoleError.apply(console, arguments); };

  var tl = document.getElementById('tl');
  var T = Number(tl.getAttribute('data-end'));
  var duration = Number(tl.getAttribute('data-duration'));
  var integrity = tl.getAttribute('data-integrity');
  var view = { v0: 0, v1: T };
  var rows = Array.prototype.slice.call(document.querySelectorAll('#tasks .row'));
  var byId = {};
  rows.forEach(function (r) { byId[r.getAttribute('data-task')] = r; });
  var axisTrack = document.getElementById('axis-track');
  var grid = document.getElementById('grid');
  var tip = document.getElementById('tip');
  var detail = document.getElementById('detail');
  var evidenceTimes = [];

  // ---- time axis --------------------------------------------------------------------------------
  function niceStep(span) {
    var raw = Math.max(span / 10, 1e3), p = Math.pow(10, Math.floor(Math.log10(raw)));
    var m = [1, 2, 5];
    for (var i = 0; i < m.length; i++) if (raw <= m[i] * p) return m[i] * p;
    return 10 * p;
  }
  function fmt(ns, step) {
    var d = step >= 1e9 ? 0 : step >= 1e8 ? 1 : step >= 1e7 ? 2 : 3;
    return (ns / 1e9).toFixed(d) + ' s';
  }
  function frac(t) { return (t - view.v0) / (view.v1 - view.v0); }
  function line(cls, t, title) {
    return '<span class="' + cls + '" style="left:' + (frac(t) * 100).toFixed(4) + '%"' +
           (title ? ' title="' + title + '"' : '') + '></span>';
  }
  function drawAxis() {
    var span = view.v1 - view.v0, step = niceStep(span), ticks = '', lines = '';
    for (var t = Math.ceil(view.v0 / step) * step; t <= view.v1 + 1; t += step) {
      var f = frac(t), edge = f < 0.03 ? ';transform:none' : f > 0.97 ? ';transform:translateX(-100%)' : '';
      ticks += '<span class="tick" style="left:' + (f * 100).toFixed(4) + '%' + edge + '">' + fmt(t, step) + '</span>';
      lines += line('gridline', t);
    }
    if (integrity !== 'complete') lines += line('logend', duration, 'the log ends here (' + integrity + ')');
    evidenceTimes.forEach(function (t) { lines += line('evtime', t); });
    axisTrack.innerHTML = ticks;
    grid.innerHTML = lines + '<span id="cursor"></span>';
    axisTrack.setAttribute('data-v0', String(view.v0));
    axisTrack.setAttribute('data-v1', String(view.v1));
    document.getElementById('view-range').textContent =
        fmt(view.v0, step) + ' \u2013 ' + fmt(view.v1, step) + ' (' + (T / span).toFixed(1) + '\u00d7)';
  }
  function setView(v0, v1) {
    var span = Math.min(T, Math.max(v1 - v0, Math.max(T / 1e5, 1e6)));
    v0 = Math.max(0, Math.min(v0, T - span));
    view.v0 = v0; view.v1 = v0 + span;
    tl.style.setProperty('--z', String(T / span));
    tl.style.setProperty('--off', String(v0 / span));
    drawAxis();
  }
  function zoomAt(factor, fx) {
    var span = view.v1 - view.v0, t = view.v0 + fx * span, ns = span / factor;
    setView(t - fx * ns, t - fx * ns + ns);
  }
  function trackFraction(clientX) {
    var r = axisTrack.getBoundingClientRect();
    return Math.min(1, Math.max(0, (clientX - r.left) / r.width));
  }

  // ---- folding ----------------------------------------------------------------------------------
  function applyFold() {
    var hideBelow = -1;  // rows are in depth-first order: below a folded row, hide deeper rows
    for (var i = 0; i < rows.length; i++) {
      var r = rows[i], d = Number(r.getAttribute('data-depth'));
      if (hideBelow >= 0 && d > hideBelow) { r.hidden = true; continue; }
      hideBelow = -1;
      r.hidden = false;
      if (r.getAttribute('data-open') === '0' && r.getAttribute('data-kids') !== '0') hideBelow = d;
    }
  }
  function openTo(id) {
    var r = byId[id];
    if (!r) return;
    for (var p = byId[r.getAttribute('data-parent')]; p; p = byId[p.getAttribute('data-parent')])
      p.setAttribute('data-open', '1');
  }
  function foldAll(how) {
    rows.forEach(function (r) {
      r.setAttribute('data-open', how === 'default' ? r.getAttribute('data-open0') : how);
    });
    applyFold();
  }

  // ---- selection: a failure's route, a finding's evidence ----------------------------------------
  function clearSelection() {
    ['on-route', 'retry-row', 'handler', 'evidence'].forEach(function (c) {
      Array.prototype.forEach.call(document.querySelectorAll('.' + c), function (el) { el.classList.remove(c); });
    });
    Array.prototype.forEach.call(document.querySelectorAll('.finding.selected'),
                                 function (el) { el.classList.remove('selected'); });
    evidenceTimes = [];
  }
  function showDetail(text) {
    document.getElementById('detail-text').textContent = text;
    detail.hidden = false;
  }
  function mark(id, cls) {
    var r = byId[id];
    if (!r) return null;
    openTo(id);
    r.classList.add(cls);
    return r;
  }
  function selectFailure(el) {
    clearSelection();
    var first = null;
    (el.getAttribute('data-route') || '').split(' ').filter(Boolean).forEach(function (id) {
      var r = mark(id, 'on-route');
      first = first || r;
    });
    mark(el.getAttribute('data-retry'), 'retry-row');
    mark(el.getAttribute('data-handler'), 'handler');
    applyFold();
    drawAxis();
    showDetail(el.getAttribute('data-tip'));
    if (first && first.scrollIntoView) first.scrollIntoView({ block: 'nearest' });
  }
  function selectFinding(li) {
    clearSelection();
    li.classList.add('selected');
    var first = null;
    (li.getAttribute('data-tasks') || '').split(' ').filter(Boolean).forEach(function (id) {
      var r = mark(id, 'evidence');
      first = first || r;
    });
    (li.getAttribute('data-failures') || '').split(' ').filter(Boolean).forEach(function (id) {
      Array.prototype.forEach.call(document.querySelectorAll('.fmark[data-failure="' + id + '"]'), function (m) {
        m.classList.add('evidence');
        var row = m.closest('.row');
        if (row) { openTo(row.getAttribute('data-task')); row.classList.add('evidence'); first = first || row; }
      });
    });
    evidenceTimes = (li.getAttribute('data-times') || '').split(' ').filter(Boolean).map(Number);
    applyFold();
    drawAxis();
    var why = li.querySelector('pre');
    showDetail(li.querySelector('.ftext').textContent + (why ? '\n' + why.textContent : ''));
    if (first && first.scrollIntoView) first.scrollIntoView({ block: 'nearest' });
  }

  // ---- anchors: #task:PATH (a finding's link, or a link from elsewhere) opens the way down to the
  // bar, scrolls to it and marks it ---------------------------------------------------------------
  function goToAnchor() {
    var id;
    try { id = decodeURIComponent(location.hash.slice(1)); } catch (e) { return null; }  // a stray %
    if (id.indexOf('task:') !== 0) return null;
    var row = document.getElementById(id);
    if (!row || !row.classList.contains('row')) return null;
    Array.prototype.forEach.call(document.querySelectorAll('.row.anchored'),
                                 function (r) { r.classList.remove('anchored'); });
    openTo(row.getAttribute('data-task'));
    row.classList.add('anchored');
    applyFold();
    if (row.scrollIntoView) row.scrollIntoView({ block: 'center' });
    return row;
  }
  window.addEventListener('hashchange', goToAnchor);

  // Fatal and unresolved failures first, then the recovered ones, each in time order.
  var failureOrder = Array.prototype.slice.call(document.querySelectorAll('.fmark.fatal, .fmark.unresolved'))
      .concat(Array.prototype.slice.call(document.querySelectorAll('.fmark.recovered')));
  var failureAt = -1;
  function nextFailure() {
    if (failureOrder.length === 0) return;
    failureAt = (failureAt + 1) % failureOrder.length;
    selectFailure(failureOrder[failureAt]);
  }

  // ---- map cursor -------------------------------------------------------------------------------
  var pathData = [];
  var pathScript = document.getElementById('path-data');
  if (pathScript) pathData = JSON.parse(pathScript.textContent);
  var mapCursor = document.getElementById('map-cursor');
  function moveMapCursor(ns) {
    if (!mapCursor || pathData.length === 0) return;
    var ms = ns / 1e6, lo = 0, hi = pathData.length - 1;
    while (lo < hi) { var mid = (lo + hi + 1) >> 1; if (pathData[mid][0] <= ms) lo = mid; else hi = mid - 1; }
    mapCursor.setAttribute('cx', pathData[lo][1]);
    mapCursor.setAttribute('cy', pathData[lo][2]);
    mapCursor.setAttribute('visibility', 'visible');
  }

  // ---- events -----------------------------------------------------------------------------------
  var drag = null, dragged = false;
  document.addEventListener('click', function (ev) {
    var t = ev.target;
    if (dragged) { dragged = false; return; }
    var tog = t.closest('.tog');
    if (tog) {
      var row = tog.closest('.row');
      row.setAttribute('data-open', row.getAttribute('data-open') === '0' ? '1' : '0');
      applyFold();
      return;
    }
    var fm = t.closest('.fmark, .rmark, .retry');
    if (fm) {
      var id = fm.getAttribute('data-failure');
      selectFailure(fm.classList.contains('fmark') ? fm : document.querySelector('.fmark[data-failure="' + id + '"]'));
      return;
    }
    var dm = t.closest('[data-finding]');
    if (dm) { selectFinding(document.querySelector('li.finding[data-finding="' + dm.getAttribute('data-finding') + '"]')); return; }
    if (t.closest('#detail-close')) { detail.hidden = true; clearSelection(); drawAxis(); return; }
    var buttons = { 'zoom-in': function () { zoomAt(2, 0.5); }, 'zoom-out': function () { zoomAt(0.5, 0.5); },
                    'zoom-fit': function () { setView(0, T); }, 'fold-all': function () { foldAll('0'); },
                    'unfold-all': function () { foldAll('1'); }, 'fold-default': function () { foldAll('default'); },
                    'next-failure': nextFailure };
    var b = t.closest('button');
    if (b && buttons[b.id]) buttons[b.id]();
  });
  document.addEventListener('dblclick', function (ev) {
    var bar = ev.target.closest('.bar, .obar');
    if (!bar) return;
    var t0 = Number(bar.getAttribute('data-t0')), t1 = Number(bar.getAttribute('data-t1')), pad = (t1 - t0) * 0.05;
    setView(t0 - pad, t1 + pad);
  });
  document.addEventListener('wheel', function (ev) {
    var onAxis = ev.target.closest && ev.target.closest('#axis');
    var onTrack = ev.target.closest && ev.target.closest('#body .track');
    if (!(onAxis || (onTrack && (ev.ctrlKey || ev.metaKey)))) return;
    ev.preventDefault();
    zoomAt(ev.deltaY < 0 ? 1.5 : 1 / 1.5, trackFraction(ev.clientX));
  }, { passive: false });
  document.addEventListener('mousedown', function (ev) {
    if (ev.button !== 0 || !ev.target.closest('#body .track') || ev.target.closest('.fmark, .rmark, .retry, .dmark')) return;
    drag = { x: ev.clientX, v0: view.v0, width: axisTrack.getBoundingClientRect().width };
    dragged = false;
    ev.preventDefault();
  });
  document.addEventListener('mousemove', function (ev) {
    if (drag) {
      var dx = ev.clientX - drag.x;
      if (Math.abs(dx) > 2) dragged = true;
      var span = view.v1 - view.v0, v0 = drag.v0 - dx / drag.width * span;
      setView(v0, v0 + span);
    }
    var el = ev.target.closest ? ev.target.closest('[data-tip]') : null;
    if (el) {
      tip.textContent = el.getAttribute('data-tip');
      tip.style.display = 'block';
      var x = ev.clientX + 14, y = ev.clientY + 14;
      if (x + tip.offsetWidth > window.innerWidth - 4) x = Math.max(4, ev.clientX - tip.offsetWidth - 14);
      if (y + tip.offsetHeight > window.innerHeight - 4) y = Math.max(4, ev.clientY - tip.offsetHeight - 14);
      tip.style.left = x + 'px';
      tip.style.top = y + 'px';
    } else {
      tip.style.display = 'none';
    }
    var cursor = document.getElementById('cursor');
    if (ev.target.closest && ev.target.closest('#body .track, #axis-track')) {
      var f = trackFraction(ev.clientX);
      cursor.style.left = (f * 100) + '%';
      cursor.style.display = 'block';
      moveMapCursor(view.v0 + f * (view.v1 - view.v0));
    } else if (cursor) {
      cursor.style.display = 'none';
    }
  });
  document.addEventListener('mouseup', function () { drag = null; });
  document.addEventListener('keydown', function (ev) {
    if (ev.target.closest && ev.target.closest('input, textarea')) return;
    if (ev.key === '+' || ev.key === '=') zoomAt(2, 0.5);
    else if (ev.key === '-') zoomAt(0.5, 0.5);
    else if (ev.key === '0') setView(0, T);
    else if (ev.key === 'Escape') { detail.hidden = true; clearSelection(); drawAxis(); }
  });

  applyFold();
  setView(0, T);
  var chart = document.getElementById('tl').getBoundingClientRect();
  document.getElementById('render-check').textContent =
      'page ' + Math.round(chart.width) + 'x' + Math.round(chart.height) + ' tasks ' + rows.length;

  // #first-failure in the URL opens the page on the first fatal failure's route, everything else
  // folded (the screenshot of tools/make-timeline-screenshot.sh).
  if (location.hash === '#first-failure') { foldAll('0'); nextFailure(); }
  goToAnchor();

  // ---- self-test: #selftest in the URL runs the page's interactions and writes what they did into
  // #selftest as JSON (tests/report/timeline_browser_test.cpp reads it with --dump-dom) -------------
  if (location.hash !== '#selftest') return;
  function visible() { return rows.filter(function (r) { return !r.hidden; }); }
  function ids(list) { return list.map(function (r) { return Number(r.getAttribute('data-task')); }); }
  function fire(el, type, init) {
    var E = type === 'wheel' ? WheelEvent : MouseEvent;
    init.bubbles = true; init.cancelable = true; init.view = window;
    el.dispatchEvent(new E(type, init));
  }
  var out = { rows: rows.length, visible0: ids(visible()) };
  out.scrollWidth = document.documentElement.scrollWidth;
  out.innerWidth = window.innerWidth;
  var folded = visible().filter(function (r) {
    return r.getAttribute('data-open') === '0' && r.getAttribute('data-kids') !== '0';
  })[0];
  if (folded) {
    out.unfolded = Number(folded.getAttribute('data-task'));
    folded.querySelector('.tog').click();
    out.visibleUnfolded = ids(visible());
    folded.querySelector('.tog').click();
    out.visibleRefolded = visible().length;
  }
  document.getElementById('unfold-all').click();
  out.visibleAll = visible().length;
  document.getElementById('fold-all').click();
  out.visibleFoldAll = ids(visible());
  document.getElementById('fold-default').click();
  out.visibleDefault = visible().length;

  var bar = visible().map(function (r) { return r.querySelector('.bar'); }).filter(function (b) {
    var w = b.getBoundingClientRect().width; return w > 20 && w < 200;
  })[0] || visible()[0].querySelector('.bar');
  var a = axisTrack.getBoundingClientRect();
  var t0 = Number(bar.getAttribute('data-t0')), t1 = Number(bar.getAttribute('data-t1'));
  var centre = a.left + a.width * ((t0 + t1) / 2 / T);
  out.zoomBar = Number(bar.closest('.row').getAttribute('data-task'));
  out.zoomBefore = { width: bar.getBoundingClientRect().width, span: view.v1 - view.v0,
                     ticks: axisTrack.querySelectorAll('.tick').length, first: axisTrack.querySelector('.tick').textContent };
  fire(bar.closest('.track'), 'wheel', { deltaY: -100, ctrlKey: true, clientX: centre, clientY: bar.getBoundingClientRect().top + 4 });
  fire(bar.closest('.track'), 'wheel', { deltaY: -100, ctrlKey: true, clientX: centre, clientY: bar.getBoundingClientRect().top + 4 });
  out.zoomAfter = { width: bar.getBoundingClientRect().width, span: view.v1 - view.v0, v0: view.v0,
                    ticks: axisTrack.querySelectorAll('.tick').length, first: axisTrack.querySelector('.tick').textContent };
  var track = bar.closest('.track'), tr = track.getBoundingClientRect(), y = tr.top + 9;
  var barLeft = bar.getBoundingClientRect().left;
  fire(track, 'mousedown', { button: 0, clientX: tr.left + tr.width / 2, clientY: y });
  fire(track, 'mousemove', { clientX: tr.left + tr.width / 2 - 100, clientY: y });
  fire(track, 'mouseup', { clientX: tr.left + tr.width / 2 - 100, clientY: y });
  dragged = false;
  out.pan = { v0Before: out.zoomAfter.v0, v0After: view.v0, span: view.v1 - view.v0, trackWidth: a.width,
              barMoved: bar.getBoundingClientRect().left - barLeft };
  document.getElementById('zoom-fit').click();
  out.fitSpan = view.v1 - view.v0;

  var lastRow = visible()[visible().length - 1];
  lastRow.scrollIntoView({ block: 'end' });
  out.scrolledBy = window.scrollY;
  out.lastRowBottom = lastRow.getBoundingClientRect().bottom;
  out.axisTop = document.getElementById('sticky').getBoundingClientRect().top;
  window.scrollTo(0, 0);

  var label = visible()[visible().length - 1].querySelector('.label');
  var lr = label.getBoundingClientRect();
  fire(label, 'mousemove', { clientX: lr.left + 20, clientY: lr.top + 5 });
  out.hover = { task: Number(label.closest('.row').getAttribute('data-task')), tip: tip.textContent,
                shown: tip.style.display === 'block', labelCut: label.scrollWidth > label.clientWidth };

  function route(fm) {
    fm.click();
    return { failure: Number(fm.getAttribute('data-failure')), fate: fm.className.replace('fmark ', ''),
             rows: ids(rows.filter(function (r) { return r.classList.contains('on-route'); })),
             retry: ids(rows.filter(function (r) { return r.classList.contains('retry-row'); })),
             allVisible: rows.every(function (r) {
               return !(r.classList.contains('on-route') || r.classList.contains('retry-row')) || !r.hidden;
             }),
             detail: document.getElementById('detail-text').textContent };
  }
  out.routes = [];
  var fatal = document.querySelector('.fmark.fatal');
  if (fatal) out.routes.push(route(fatal));
  var retried = document.querySelector('.fmark.recovered:not([data-retry="0"])');
  if (retried) out.routes.push(route(retried));
  var unresolved = document.querySelector('.fmark.unresolved');
  if (unresolved) out.routes.push(route(unresolved));
  out.findings = Array.prototype.slice.call(document.querySelectorAll('li.finding'), 0, 12).map(function (li) {
    li.click();
    return { text: li.querySelector('.ftext').textContent, tasks: li.getAttribute('data-tasks'),
             evidence: ids(rows.filter(function (r) { return r.classList.contains('evidence'); })),
             allVisible: rows.every(function (r) { return !r.classList.contains('evidence') || !r.hidden; }),
             timeLines: grid.querySelectorAll('.evtime').length };
  });
  out.anchors = Array.prototype.slice.call(document.querySelectorAll('a.to-bar'), 0, 12).map(function (a) {
    foldAll('0');
    var target = document.getElementById(decodeURIComponent(a.getAttribute('href').slice(1)));
    var hiddenBefore = target ? target.hidden : null;
    history.replaceState(null, '', a.getAttribute('href'));
    var reached = goToAnchor();
    return { href: a.getAttribute('href'), text: a.textContent, target: target ? target.id : null,
             task: target ? Number(target.getAttribute('data-task')) : null, hiddenBefore: hiddenBefore,
             reached: target !== null && reached === target, visible: target ? !target.hidden : false };
  });
  // The deepest bar whose path holds a `#` (a retry), reached by its anchor with everything folded.
  var deep = rows.filter(function (r) { return r.id.indexOf('#') >= 0; }).sort(function (a, b) {
    return Number(b.getAttribute('data-depth')) - Number(a.getAttribute('data-depth'));
  })[0];
  if (deep) {
    foldAll('0');
    var deepHidden = deep.hidden;
    history.replaceState(null, '', '#' + encodeURIComponent(deep.id));
    out.deepAnchor = { id: deep.id, depth: Number(deep.getAttribute('data-depth')), hiddenBefore: deepHidden,
                       reached: goToAnchor() === deep, visible: !deep.hidden };
  }
  history.replaceState(null, '', '#selftest');
  foldAll('default');
  out.logEnd = grid.querySelectorAll('.logend').length;
  out.places = Array.prototype.map.call(document.querySelectorAll('.place'), function (p) { return p.getAttribute('data-place'); });
  out.errors = errors.textContent;
  document.getElementById('selftest').textContent = JSON.stringify(out);
})();
)JS";

}  // namespace cramq::report
