// pdrnav browser console (docs/console.md, "HTTP interface"). Plain JS, no build step: the
// console embeds this file. Map coordinates are ENU metres; Leaflet latlng = [y, x].
(function () {
  'use strict';

  var GREY = '#9a9a9a';
  var SAMPLES = 10000;  // frame-time and latency samples kept for window.pdrnavConsole.stats()

  var token = new URLSearchParams(location.search).get('token') || '';
  var config = null;
  var map = null;
  var walkers = new Map();  // name -> walker state
  var dirty = new Set();    // walkers whose marker/label/row wait for the next frame
  var connected = false;
  var snapshots = 0;
  var lastSnapshot = {};    // name -> points right after the last snapshot (for the reload test)
  var markFor = null;       // walker name while "Mark here" waits for a map click
  var followed = null;      // walker name the map follows
  var fittedOnce = false;
  var source = null;
  var $ = function (id) { return document.getElementById(id); };

  // ---- requests ------------------------------------------------------------------------------

  // Every /api/ request carries the token (query for EventSource and downloads, header too).
  function api(path) {
    if (!token) return path;
    return path + (path.indexOf('?') < 0 ? '?' : '&') + 'token=' + encodeURIComponent(token);
  }
  function headers(extra) {
    var h = extra || {};
    if (token) h.Authorization = 'Bearer ' + token;
    return h;
  }
  function errorText(r) {
    return r.text().then(function (t) {
      try { var j = JSON.parse(t); if (j && j.error) return j.error; } catch (e) { /* not JSON */ }
      return t || r.statusText;
    });
  }
  function say(el, text, isError) {
    el.textContent = text;
    el.classList.toggle('error', !!isError);
  }
  function command(body, what) {
    return fetch(api('/api/command'), {
      method: 'POST',
      headers: headers({ 'Content-Type': 'application/json' }),
      body: JSON.stringify(body)
    }).then(function (r) {
      if (r.ok) { say($('cmd-msg'), what + ': sent'); return true; }
      return errorText(r).then(function (t) {
        say($('cmd-msg'), what + ' failed (' + r.status + '): ' + t, true);
        return false;
      });
    }, function (e) {
      say($('cmd-msg'), what + ' failed: ' + e.message, true);
      return false;
    });
  }

  // ---- measurements (window.pdrnavConsole.stats) ---------------------------------------------

  function Ring(n) { this.a = new Float64Array(n); this.n = 0; this.total = 0; }
  Ring.prototype.push = function (v) { this.a[this.n % this.a.length] = v; this.n++; this.total++; };
  Ring.prototype.clear = function () { this.n = 0; this.total = 0; };
  Ring.prototype.summary = function () {
    var k = Math.min(this.n, this.a.length);
    var v = Array.prototype.slice.call(this.a, 0, k).sort(function (x, y) { return x - y; });
    function pct(p) { return k ? v[Math.min(k - 1, Math.floor(p / 100 * k))] : null; }
    return { count: this.total, p50: pct(50), p99: pct(99), max: k ? v[k - 1] : null };
  };
  var frameTimes = new Ring(SAMPLES);
  var latencies = new Ring(SAMPLES);
  // Walkers whose footfalls were just drawn: the status that follows gives footfall_unix_ms.
  var latencyPending = new Map();  // name -> performance.now() when the footfalls were applied
  var lastMeasured = new Map();    // name -> footfall_unix_ms already measured

  // ---- the metric grid -------------------------------------------------------------------------

  function niceStep(v) {
    var e = Math.pow(10, Math.floor(Math.log10(v)));
    var f = v / e;
    return (f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10) * e;
  }
  function metres(v, step) {
    var d = step >= 1 ? 0 : Math.min(6, Math.ceil(-Math.log10(step)));
    return (Math.abs(v) < step / 2 ? 0 : v).toFixed(d) + ' m';
  }
  // A canvas the size of the map in a pane under the tracks, redrawn as the view moves
  // (a handful of lines: cheaper and crisper than polylines re-made at every zoom).
  var MetricGrid = L.Layer.extend({
    onAdd: function (m) {
      this._canvas = L.DomUtil.create('canvas', 'pdr-grid');
      m.getPane('gridPane').appendChild(this._canvas);
      m.on('move resize viewreset zoomend', this._redraw, this);
      m.on('zoomstart', this._hide, this);
      this._redraw();
    },
    onRemove: function (m) {
      m.off('move resize viewreset zoomend', this._redraw, this);
      m.off('zoomstart', this._hide, this);
      L.DomUtil.remove(this._canvas);
    },
    _hide: function () { this._canvas.style.visibility = 'hidden'; },
    _redraw: function () {
      var m = this._map, c = this._canvas, size = m.getSize(), dpr = window.devicePixelRatio || 1;
      if (!size.x || !size.y) return;
      L.DomUtil.setPosition(c, m.containerPointToLayerPoint([0, 0]));
      if (c.width !== Math.round(size.x * dpr) || c.height !== Math.round(size.y * dpr)) {
        c.width = Math.round(size.x * dpr);
        c.height = Math.round(size.y * dpr);
        c.style.width = size.x + 'px';
        c.style.height = size.y + 'px';
      }
      c.style.visibility = '';
      var g = c.getContext('2d');
      g.setTransform(dpr, 0, 0, dpr, 0, 0);
      g.clearRect(0, 0, size.x, size.y);
      var scale = m.getZoomScale(m.getZoom(), 0);  // pixels per metre (CRS.Simple)
      var step = niceStep(90 / scale);
      var lead = Math.round(step / Math.pow(10, Math.floor(Math.log10(step) + 1e-9)));
      var minor = step / (lead === 2 ? 4 : 5);
      var b = m.getBounds();
      var west = b.getWest(), east = b.getEast(), south = b.getSouth(), north = b.getNorth();
      var origin = m.latLngToContainerPoint([0, 0]);
      function px(x) { return origin.x + x * scale; }
      function py(y) { return origin.y - y * scale; }
      function lines(s, style, width) {
        g.beginPath();
        for (var x = Math.ceil(west / s) * s; x <= east; x += s) { var X = Math.round(px(x)) + 0.5; g.moveTo(X, 0); g.lineTo(X, size.y); }
        for (var y = Math.ceil(south / s) * s; y <= north; y += s) { var Y = Math.round(py(y)) + 0.5; g.moveTo(0, Y); g.lineTo(size.x, Y); }
        g.strokeStyle = style;
        g.lineWidth = width;
        g.stroke();
      }
      if (minor * scale >= 14) lines(minor, 'rgba(0,0,0,0.06)', 1);
      lines(step, 'rgba(0,0,0,0.16)', 1);
      // The axes through the origin (the walk's start).
      g.beginPath();
      g.moveTo(Math.round(px(0)) + 0.5, 0); g.lineTo(Math.round(px(0)) + 0.5, size.y);
      g.moveTo(0, Math.round(py(0)) + 0.5); g.lineTo(size.x, Math.round(py(0)) + 0.5);
      g.strokeStyle = 'rgba(0,0,0,0.35)';
      g.stroke();
      // Labels with a white halo, clear of the zoom buttons (top left) and the scale (bottom left).
      g.font = '11px system-ui, sans-serif';
      g.lineWidth = 3;
      g.strokeStyle = 'rgba(255,255,255,0.95)';
      g.fillStyle = '#444';
      g.textBaseline = 'bottom';
      g.textAlign = 'left';
      for (var x = Math.ceil(west / step) * step; x <= east; x += step) {
        var X = px(x);
        if (X < 190 || X > size.x - 30) continue;
        var t = metres(x, step);
        g.strokeText(t, X + 3, size.y - 4);
        g.fillText(t, X + 3, size.y - 4);
      }
      g.textBaseline = 'bottom';
      for (var y = Math.ceil(south / step) * step; y <= north; y += step) {
        var Y = py(y);
        if (Y < 100 || Y > size.y - 30) continue;
        var u = metres(y, step);
        g.strokeText(u, 4, Y - 2);
        g.fillText(u, 4, Y - 2);
      }
    }
  });

  // ---- the tracks ----------------------------------------------------------------------------

  // Every track on one canvas, drawn here rather than as Leaflet polylines: Leaflet's canvas
  // renderer clears and redraws every path under a changed one, so with 50 overlapping tracks
  // each footfall redrew all of them (60 % of the page's main thread at 50 walkers, 10x). Here
  // new footfalls add their segments on top of what is drawn, and the whole picture is drawn
  // again only when the view changes (L.Canvas sizes, places and zoom-animates the canvas,
  // then calls _updatePaths) or a track's look changes.
  var TrackCanvas = L.Canvas.extend({
    options: { padding: 0.3 },
    initialize: function (options) {
      L.Canvas.prototype.initialize.call(this, options);
      this._tracks = [];
      this._whole = true;
    },
    add: function (color) {
      var t = { xy: new Float64Array(256), n: 0, drawn: 0, color: color, visible: true };
      this._tracks.push(t);
      return t;
    },
    drop: function (t) {
      var i = this._tracks.indexOf(t);
      if (i >= 0) this._tracks.splice(i, 1);
      this._whole = true;
    },
    append: function (t, x, y) {
      if (2 * t.n + 2 > t.xy.length) {
        var bigger = new Float64Array(t.xy.length * 2);
        bigger.set(t.xy);
        t.xy = bigger;
      }
      t.xy[2 * t.n] = x;
      t.xy[2 * t.n + 1] = y;
      t.n++;
    },
    clearTrack: function (t) { t.n = 0; t.drawn = 0; this._whole = true; },
    restyle: function () { this._whole = true; },
    // Called once a frame: what changed since the last one.
    flush: function () {
      if (!this._map || !this._ctx) return;
      if (this._whole) return this._drawAll();
      var f = this._frame();
      for (var i = 0; i < this._tracks.length; i++) {
        var t = this._tracks[i];
        if (t.visible && t.drawn < t.n) this._stroke(t, Math.max(0, t.drawn - 1), f);
        t.drawn = t.n;
      }
    },
    _updatePaths: function () { this._drawAll(); },  // the view changed: the canvas was just reset
    _drawAll: function () {
      this._whole = false;
      if (!this._map || !this._ctx) return;
      var c = this._ctx;
      c.save();
      c.setTransform(1, 0, 0, 1, 0, 0);
      c.clearRect(0, 0, this._container.width, this._container.height);
      c.restore();
      var f = this._frame();
      for (var i = 0; i < this._tracks.length; i++) {
        var t = this._tracks[i];
        if (t.visible && t.n) this._stroke(t, 0, f);
        t.drawn = t.n;
      }
    },
    // ENU metres to this canvas's layer pixels: CRS.Simple is affine.
    _frame: function () {
      var o = this._map.latLngToLayerPoint([0, 0]), e = this._map.latLngToLayerPoint([1, 1]);
      return { ox: o.x, oy: o.y, ax: e.x - o.x, ay: e.y - o.y };
    },
    _stroke: function (t, from, f) {
      var c = this._ctx, xy = t.xy, n = t.n;
      var x = f.ox + xy[2 * from] * f.ax, y = f.oy + xy[2 * from + 1] * f.ay, lx = x, ly = y;
      c.beginPath();
      c.moveTo(x, y);
      if (n - from === 1) c.lineTo(x + 0.01, y);  // one point: a dot
      for (var i = from + 1; i < n; i++) {
        x = f.ox + xy[2 * i] * f.ax;
        y = f.oy + xy[2 * i + 1] * f.ay;
        // Points less than a pixel apart add nothing at this zoom (a long track zoomed out).
        if (i < n - 1 && Math.abs(x - lx) < 0.8 && Math.abs(y - ly) < 0.8) continue;
        c.lineTo(x, y);
        lx = x;
        ly = y;
      }
      c.lineCap = 'round';
      c.lineJoin = 'round';
      // A thin dark casing first: the palette's yellow (and the grey of a silent walker)
      // would vanish on the light grid or a pale site plan without it.
      c.strokeStyle = 'rgba(0,0,0,0.45)';
      c.lineWidth = 4.5;
      c.stroke();
      c.strokeStyle = t.color;
      c.globalAlpha = 0.9;
      c.lineWidth = 3;
      c.stroke();
      c.globalAlpha = 1;
    }
  });
  var tracks = null;

  // ---- walkers -------------------------------------------------------------------------------

  // The marker's own element: the position dot, the walking direction and the label beside
  // them. (Leaflet's tooltips measure themselves, a forced layout, at every move: 50 labels
  // made frames of 60 ms.) The same element goes back on the map when a walker is shown again.
  function makeMarker(w) {
    var el = document.createElement('div');
    el.className = 'pdr-walker';
    el.innerHTML = '<svg width="36" height="36" viewBox="-18 -18 36 36" aria-hidden="true">' +
      '<path class="arrow" d="M0,-17 L7,-5 L0,-7.5 L-7,-5 Z"/><circle class="dot" r="5"/></svg>' +
      '<div class="pdr-label"><div><span class="who"></span> <span class="age"></span></div><div class="what"></div></div>';
    w.arrowEl = el.querySelector('.arrow');
    w.dotEl = el.querySelector('.dot');
    w.labelEl = el.querySelector('.pdr-label');
    w.whoEl = el.querySelector('.who');
    w.ageEl = el.querySelector('.age');
    w.whatEl = el.querySelector('.what');
    w.iconEl = el;
    w.marker = L.marker([0, 0], {
      icon: L.divIcon({ className: 'pdr-pos', iconSize: [36, 36], iconAnchor: [18, 18], html: el }),
      interactive: false,
      keyboard: false
    });
  }

  function makeWalker(name, color) {
    var w = {
      name: name,
      color: color || '#3366cc',
      lastStep: -Infinity,
      lastPoint: null,
      status: null,
      receivedAt: 0,   // performance.now() of the last status
      visible: true,
      grey: false,
      pendingContext: null,  // {value, until}: the operator's choice until the node confirms it
      painted: null,   // the colour the walker is drawn in
      shownAt: null, shownSigma: null, shownHeading: undefined, followAt: null,
      track: null, marker: null, circle: null, row: null
    };
    w.track = tracks.add(w.color);
    w.circle = L.circle([0, 0], { radius: 0, color: w.color, weight: 1, opacity: 0.6, fillOpacity: 0.08, interactive: false });
    makeMarker(w);
    setText(w.whoEl, name);
    makeRow(w);
    paint(w);
    walkers.set(name, w);
    placeRow(w);
    updateCount();
    return w;
  }

  function removeWalker(w) {
    tracks.drop(w.track);
    w.circle.remove();
    w.marker.remove();
    w.row.remove();
    walkers.delete(w.name);
    dirty.delete(w.name);
    if (followed === w.name) followed = null;
    if (markFor === w.name) endMark();
    updateCount();
  }

  function updateCount() {
    $('team-count').textContent = walkers.size ? '(' + walkers.size + ')' : '';
    $('no-walkers').hidden = walkers.size > 0;
  }

  function setColor(w, color) {
    if (!color || color === w.color) return;
    w.color = color;
    w.row.querySelector('.swatch').style.background = color;
    paint(w);
  }

  // Track points: POINT = [step, x, y, z, heading_deg, sigma_horizontal_m, t].
  function addPoints(w, points, replace) {
    if (replace) {
      w.lastStep = -Infinity;
      w.lastPoint = null;
      tracks.clearTrack(w.track);
    }
    var added = 0;
    for (var i = 0; i < points.length; i++) {
      var p = points[i];
      if (!(p[0] > w.lastStep)) continue;
      tracks.append(w.track, p[1], p[2]);
      w.lastStep = p[0];
      w.lastPoint = p;
      added++;
    }
    if (added || replace) dirty.add(w.name);
    return added;
  }

  function position(w) {
    var s = w.status;
    if (s && s.x != null && s.y != null) return { x: s.x, y: s.y, h: s.heading_deg, sigma: s.sigma_horizontal_m };
    var p = w.lastPoint;
    if (p) return { x: p[1], y: p[2], h: p[4], sigma: p[5] };
    return null;
  }

  function localAge(w, now) {
    var s = w.status;
    if (!s || s.age_s == null) return null;
    return s.age_s + (now - w.receivedAt) / 1000;
  }

  function isGrey(w, now) {
    var s = w.status;
    if (!s) return false;
    if (s.silent) return true;
    var a = localAge(w, now);
    return a != null && config && a > config.silent_after_s;
  }

  function ageText(a) {
    if (a == null) return '';
    if (a < 1) return '<1 s';
    if (a < 120) return Math.floor(a) + ' s';
    if (a < 7200) return Math.floor(a / 60) + ' min';
    return Math.floor(a / 3600) + ' h';
  }

  // "indoor · set" (the operator's), "outdoor · auto" (the classifier's); a deployment
  // without contexts has neither.
  function contextText(s) {
    if (!s) return '';
    if (!s.context) return 'no context';
    return s.context + ' · ' + (s.context_automatic ? 'auto' : 'set');
  }

  // The walker's colour, or grey when silent: written only when it changes.
  function paint(w) {
    var c = w.grey ? GREY : w.color;
    if (w.painted === c) return;
    w.painted = c;
    w.track.color = c;
    tracks.restyle();
    w.circle.setStyle({ color: c });
    w.arrowEl.style.fill = c;
    w.dotEl.style.fill = c;
    w.labelEl.style.setProperty('--c', c);
    w.iconEl.classList.toggle('grey', w.grey);
    w.row.classList.toggle('grey', w.grey);
  }

  function showHeading(w, h) {
    if (h === w.shownHeading) return;
    w.shownHeading = h;
    w.arrowEl.style.display = h == null ? 'none' : '';
    // Compass degrees clockwise from north, north up: an SVG rotation clockwise on the screen.
    if (h != null) w.arrowEl.setAttribute('transform', 'rotate(' + h.toFixed(1) + ')');
  }

  // Marker, circle, label and row of one walker, at most once per frame; each write only
  // when its value changed (a moved circle makes the canvas redraw what lies under it).
  function render(w, now) {
    var pos = position(w);
    if (w.visible && pos) {
      if (!w.shownAt || w.shownAt.x !== pos.x || w.shownAt.y !== pos.y) {
        var ll = L.latLng(pos.y, pos.x);
        w.marker.setLatLng(ll);
        w.circle.setLatLng(ll);
        w.shownAt = { x: pos.x, y: pos.y };
        declutterDue = true;
      }
      var sigma = pos.sigma > 0 ? pos.sigma : 0;
      if (sigma !== w.shownSigma) { w.circle.setRadius(sigma); w.shownSigma = sigma; }
      if (!map.hasLayer(w.marker)) { w.marker.addTo(map); w.circle.addTo(map); declutterDue = true; }
      showHeading(w, pos.h == null ? null : pos.h);
      if (followed === w.name && (!w.followAt || w.followAt.x !== pos.x || w.followAt.y !== pos.y)) {
        w.followAt = { x: pos.x, y: pos.y };
        map.panTo([pos.y, pos.x], { animate: true, duration: 0.3 });
      }
    } else if (map.hasLayer(w.marker)) {
      w.marker.remove();
      w.circle.remove();
      declutterDue = true;
    }
    var s = w.status;
    var a = localAge(w, now);
    w.grey = isGrey(w, now);
    paint(w);
    var age = (w.grey ? 'SILENT ' : '') + ageText(a);
    var what = contextText(s) + (s && s.active_aid ? ' · ' + s.active_aid : '');
    setText(w.ageEl, age);
    if (setText(w.whatEl, what)) declutterDue = true;
    var info = [age || 'no news yet'];
    if (s && s.active_aid) info.push(s.active_aid);
    if (s && s.distance_m != null) info.push(s.distance_m.toFixed(0) + ' m');
    if (s && s.footfalls != null) info.push(s.footfalls + ' steps');
    if (s && s.last_warning) info.push(s.last_warning);
    var infoText = info.join(' · ');
    if (w.infoText !== infoText) {
      w.infoText = infoText;
      w.infoEl.textContent = infoText;
      w.infoEl.title = infoText;
    }
    syncSelect(w, now);
  }
  function setText(el, t) {
    if (el.textContent === t) return false;
    el.textContent = t;
    return true;
  }

  // ---- side panel ----------------------------------------------------------------------------

  function makeRow(w) {
    var li = document.createElement('li');
    li.className = 'walker';
    li.dataset.walker = w.name;
    li.innerHTML =
      '<div class="line1">' +
      '<input type="checkbox" class="visible" checked>' +
      '<span class="swatch" aria-hidden="true"></span>' +
      '<button type="button" class="name" title="Centre the map on this walker"></button>' +
      '<select class="context"></select>' +
      '</div><div class="line2">' +
      '<button type="button" class="mark" title="Then click the map where this walker is">Mark here</button>' +
      '<button type="button" class="follow" aria-pressed="false">Follow</button>' +
      '<span class="info"></span></div>';
    li.querySelector('.swatch').style.background = w.color;
    w.infoEl = li.querySelector('.info');
    li.querySelector('.name').textContent = w.name;
    li.querySelector('.visible').setAttribute('aria-label', 'Show ' + w.name + ' on the map');
    var sel = w.selEl = li.querySelector('.context');
    sel.setAttribute('aria-label', 'Context of ' + w.name);
    fillContexts(sel);
    li.querySelector('.mark').setAttribute('aria-label', 'Mark here: ' + w.name + ' (then click the map)');
    li.querySelector('.follow').setAttribute('aria-label', 'Follow ' + w.name);

    li.querySelector('.visible').addEventListener('change', function (e) { setVisible(w, e.target.checked); });
    li.querySelector('.name').addEventListener('click', function () {
      var p = position(w);
      if (p) map.panTo([p.y, p.x]);
    });
    sel.addEventListener('change', function () {
      var v = sel.value;
      w.pendingContext = { value: v, until: performance.now() + 5000 };
      command({ walker: w.name, context: v }, w.name + ' context ' + v);
    });
    li.querySelector('.mark').addEventListener('click', function () {
      if (markFor === w.name) endMark(); else startMark(w.name);
    });
    li.querySelector('.follow').addEventListener('click', function () {
      setFollow(followed === w.name ? null : w.name);
    });
    w.row = li;
  }

  function fillContexts(sel) {
    var list = (config && config.contexts) || ['outdoor', 'indoor', 'tunnel'];
    sel.innerHTML = '';
    var auto = document.createElement('option');
    auto.value = 'auto';
    auto.textContent = 'auto';
    sel.appendChild(auto);
    list.forEach(function (c) {
      var o = document.createElement('option');
      o.value = c;
      o.textContent = c;
      sel.appendChild(o);
    });
  }

  // The select shows what the node does ("auto (outdoor)" or the commanded context), except
  // just after the operator chose: until the node confirms, or 5 s.
  function syncSelect(w, now) {
    var sel = w.selEl;
    var s = w.status;
    var autoOpt = sel.options[0];
    var autoText = s && s.context_automatic && s.context ? 'auto (' + s.context + ')' : 'auto';
    if (autoOpt.textContent !== autoText) autoOpt.textContent = autoText;
    var actual = !s ? 'auto' : s.context_automatic ? 'auto' : s.context;
    var p = w.pendingContext;
    if (p && (p.value === actual || now > p.until)) w.pendingContext = p = null;
    var want = p ? p.value : actual;
    if (!want || document.activeElement === sel && p) return;
    if (![].some.call(sel.options, function (o) { return o.value === want; })) {
      var o = document.createElement('option');
      o.value = want;
      o.textContent = want;
      sel.appendChild(o);
    }
    if (sel.value !== want) sel.value = want;
  }

  function placeRow(w) {
    var list = $('walkers');
    var before = null;
    for (var i = 0; i < list.children.length; i++) {
      if (list.children[i].dataset.walker.localeCompare(w.name, undefined, { numeric: true }) > 0) { before = list.children[i]; break; }
    }
    list.insertBefore(w.row, before);
  }

  function setVisible(w, on) {
    w.visible = on;
    w.row.classList.toggle('hidden-walker', !on);
    w.track.visible = on;
    tracks.restyle();
    dirty.add(w.name);
  }

  function setFollow(name) {
    followed = name;
    walkers.forEach(function (w) {
      w.row.querySelector('.follow').setAttribute('aria-pressed', String(w.name === name));
      w.followAt = null;
    });
    if (name) dirty.add(name);
  }

  function startMark(name) {
    markFor = name;
    $('map').classList.add('marking');
    var hint = $('mark-hint');
    hint.textContent = 'Click the map where ' + name + ' is now (Enter on the map: its centre; Esc cancels).';
    hint.hidden = false;
    walkers.forEach(function (w) { w.row.querySelector('.mark').setAttribute('aria-pressed', String(w.name === name)); });
  }
  function endMark() {
    markFor = null;
    $('map').classList.remove('marking');
    $('mark-hint').hidden = true;
    walkers.forEach(function (w) { w.row.querySelector('.mark').setAttribute('aria-pressed', 'false'); });
  }

  function fitAll() {
    var b = null;
    walkers.forEach(function (w) {
      if (!w.visible) return;
      var t = w.track;
      for (var i = 0; i < t.n; i++) {
        var q = L.latLng(t.xy[2 * i + 1], t.xy[2 * i]);
        if (b) b.extend(q); else b = L.latLngBounds(q, q);
      }
      var p = position(w);
      if (p) { var r = L.latLng(p.y, p.x); if (b) b.extend(r); else b = L.latLngBounds(r, r); }
    });
    if (!b) return false;
    // A walk of a few metres should not zoom in to millimetres.
    var c = b.getCenter(), half = 10;
    b.extend([c.lat - half, c.lng - half]).extend([c.lat + half, c.lng + half]);
    map.fitBounds(b, { padding: [40, 40], animate: false });
    return true;
  }

  var FORMAT = { kml: 'KML', geojson: 'GeoJSON', gpx: 'GPX' };
  function exportTracks(ext) {
    var names = [];
    walkers.forEach(function (w) { if (w.visible) names.push(w.name); });
    var msg = $('export-msg');
    if (!names.length) { say(msg, 'No visible walker to export.', true); return Promise.resolve(false); }
    say(msg, 'Exporting ' + FORMAT[ext] + '…');
    var url = api('/api/export.' + ext + '?walkers=' + names.map(encodeURIComponent).join(','));
    return fetch(url, { headers: headers() }).then(function (r) {
      if (!r.ok) {
        return errorText(r).then(function (t) {
          say(msg, FORMAT[ext] + ' export failed (' + r.status + '): ' + t, true);
          return false;
        });
      }
      var file = 'pdrnav-team.' + ext;
      var cd = r.headers.get('Content-Disposition') || '';
      var m = /filename\*?=(?:UTF-8'')?"?([^";]+)"?/i.exec(cd);
      if (m) file = decodeURIComponent(m[1]);
      return r.blob().then(function (blob) {
        var a = document.createElement('a');
        a.href = URL.createObjectURL(blob);
        a.download = file;
        document.body.appendChild(a);
        a.click();
        a.remove();
        setTimeout(function () { URL.revokeObjectURL(a.href); }, 60000);
        say(msg, 'Saved ' + file + ' (' + names.length + ' walker' + (names.length > 1 ? 's' : '') + ', ' + blob.size + ' bytes).');
        return true;
      });
    }, function (e) {
      say(msg, FORMAT[ext] + ' export failed: ' + e.message, true);
      return false;
    });
  }

  // ---- events --------------------------------------------------------------------------------

  function walkerFor(name, color) {
    return walkers.get(name) || makeWalker(name, color);
  }

  function applyStatus(w, s, now) {
    setColor(w, s.color);
    w.status = s;
    w.receivedAt = now;
    dirty.add(w.name);
  }

  function onSnapshot(d) {
    var now = performance.now();
    var seen = new Set();
    (d.walkers || []).forEach(function (s) {
      var w = walkerFor(s.name, s.color);
      seen.add(s.name);
      addPoints(w, s.track || [], true);
      applyStatus(w, s, now);
    });
    walkers.forEach(function (w) { if (!seen.has(w.name)) removeWalker(w); });
    latencyPending.clear();
    snapshots++;
    lastSnapshot = {};
    walkers.forEach(function (w) { lastSnapshot[w.name] = w.track.n; });
    setConnected(true);
    if (!fittedOnce && fitAll()) fittedOnce = true;
  }

  function onFootfalls(d) {
    var now = performance.now();
    (d.walkers || []).forEach(function (f) {
      var w = walkerFor(f.name);
      if (addPoints(w, f.points || [], !!f.replace) > 0) latencyPending.set(w.name, now);
    });
    if (!fittedOnce && fitAll()) fittedOnce = true;
  }

  function onStatus(d) {
    var now = performance.now();
    var due = [];
    (d.walkers || []).forEach(function (s) {
      applyStatus(walkerFor(s.name, s.color), s, now);
      var at = latencyPending.get(s.name);
      if (at === undefined) return;
      latencyPending.delete(s.name);
      var ms = s.footfall_unix_ms;
      if (ms == null || lastMeasured.get(s.name) === ms || now - at > 2000) return;
      lastMeasured.set(s.name, ms);
      due.push(ms);
    });
    // The new segments are drawn at the start of the next frame (the frame loop's callback,
    // asked for before this one): measure in a task after that frame, i.e. after its paint.
    if (due.length) {
      requestAnimationFrame(function () {
        setTimeout(function () {
          var t = Date.now();
          for (var i = 0; i < due.length; i++) latencies.push(t - due[i]);
        }, 0);
      });
    }
  }

  function setConnected(up) {
    connected = up;
    var c = $('conn');
    c.textContent = up ? 'live' : 'disconnected';
    c.className = 'conn ' + (up ? 'conn-up' : 'conn-down');
    var b = $('banner');
    if (up) { b.hidden = true; b.textContent = ''; }
    else { b.textContent = 'Connection to the console lost: reconnecting… (positions and ages shown are the last known)'; b.hidden = false; }
  }

  function handler(fn, kind) {
    return function (e) {
      var d;
      try { d = JSON.parse(e.data); } catch (x) { console.error('pdrnav: bad ' + kind + ' event', x); return; }
      fn(d);
    };
  }

  function connect() {
    if (source) source.close();
    source = new EventSource(api('/api/events'));
    source.addEventListener('snapshot', handler(onSnapshot, 'snapshot'));
    source.addEventListener('footfalls', handler(onFootfalls, 'footfalls'));
    source.addEventListener('status', handler(onStatus, 'status'));
    source.onerror = function () {
      setConnected(false);
      // EventSource retries by itself, except after an HTTP error (e.g. 401): then it is closed.
      if (source.readyState === EventSource.CLOSED) setTimeout(connect, 3000);
    };
  }

  // ---- labels that do not cover each other ---------------------------------------------------

  // Each label goes right of its marker, else above or below that, else on the left; one that
  // finds no free place is hidden (the panel still has it). At most 4 times a second: it reads
  // the labels' sizes (one layout for all of them).
  var declutterDue = true, lastDeclutter = 0;
  var SLOTS = [[1, 0], [1, 1], [1, -1], [-1, 0], [-1, 1], [-1, -1], [1, 2], [1, -2], [-1, 2], [-1, -2]];
  function declutter(now) {
    declutterDue = false;
    lastDeclutter = now;
    var size = map.getSize(), items = [];
    walkers.forEach(function (w) { if (w.visible && w.shownAt && map.hasLayer(w.marker)) items.push(w); });
    items.forEach(function (w) { w.labelW = w.labelEl.offsetWidth; w.labelH = w.labelEl.offsetHeight; });
    // The followed walker first, then the ones still heard, then by name.
    items.sort(function (a, b) {
      return (b.name === followed) - (a.name === followed) || a.grey - b.grey || a.name.localeCompare(b.name, undefined, { numeric: true });
    });
    var placed = [];
    items.forEach(function (w) {
      var p = map.latLngToContainerPoint([w.shownAt.y, w.shownAt.x]);
      var lw = w.labelW, lh = w.labelH, slot = null, box = null;
      var onScreen = p.x > -200 && p.y > -50 && p.x < size.x + 200 && p.y < size.y + 50;
      for (var i = 0; onScreen && i < SLOTS.length && !slot; i++) {
        var side = SLOTS[i][0], dy = SLOTS[i][1] * (lh + 2);
        var l = side > 0 ? p.x + 14 : p.x - 14 - lw, t = p.y - lh / 2 + dy;
        var b = { l: l, t: t, r: l + lw, b: t + lh }, free = true;
        for (var k = 0; k < placed.length && free; k++) {
          var q = placed[k];
          free = b.r <= q.l || b.l >= q.r || b.b <= q.t || b.t >= q.b;
        }
        if (free) { slot = SLOTS[i]; box = b; }
      }
      if (box) placed.push(box);
      var key = slot ? slot.join() : 'hidden';
      if (w.labelSlot === key) return;
      w.labelSlot = key;
      w.labelEl.style.visibility = slot ? '' : 'hidden';
      if (slot) {
        // left: 32px in the 36 px icon; on the left side the label's right edge is 4 px.
        var dx = slot[0] > 0 ? 0 : -(28 + lw);
        w.labelEl.style.transform = 'translate(' + dx + 'px, calc(-50% + ' + slot[1] * (lh + 2) + 'px))';
      }
    });
  }

  // ---- the frame loop ------------------------------------------------------------------------

  var lastFrame = null, lastTick = 0;
  function frame(ts) {
    if (lastFrame !== null) frameTimes.push(ts - lastFrame);
    lastFrame = ts;
    var now = performance.now();
    // Ages count up and silence is judged locally every second, between status events too.
    if (now - lastTick >= 1000) {
      lastTick = now;
      walkers.forEach(function (w) { dirty.add(w.name); });
    }
    tracks.flush();
    if (dirty.size) {
      dirty.forEach(function (name) { var w = walkers.get(name); if (w) render(w, now); });
      dirty.clear();
    }
    if (declutterDue && now - lastDeclutter >= 250) declutter(now);
    requestAnimationFrame(frame);
  }

  // ---- start ---------------------------------------------------------------------------------

  function start(cfg) {
    config = cfg;
    var site = 'domain ' + cfg.domain + (cfg.secure ? ' · secure' : '') + ' · silent after ' + cfg.silent_after_s + ' s';
    if (cfg.origin) site += ' · origin ' + cfg.origin.lat_deg.toFixed(5) + ', ' + cfg.origin.lon_deg.toFixed(5);
    $('site').textContent = site;
    map = L.map('map', {
      crs: L.CRS.Simple,
      preferCanvas: true,  // one canvas for every track: 50 walkers x thousands of points
      minZoom: -8,
      maxZoom: 7,
      zoomSnap: 0.25,
      zoomDelta: 0.5,
      attributionControl: false
    });
    map.createPane('planPane').style.zIndex = 250;
    map.createPane('gridPane').style.zIndex = 350;
    map.getPane('gridPane').style.pointerEvents = 'none';
    map.setView([0, 0], 2);
    L.control.scale({ imperial: false, maxWidth: 160 }).addTo(map);
    var grid = new MetricGrid().addTo(map);
    tracks = new TrackCanvas().addTo(map);
    $('grid-on').addEventListener('change', function (e) { if (e.target.checked) grid.addTo(map); else grid.remove(); });
    if (cfg.overlay && cfg.overlay.url && cfg.overlay.bounds) {
      var plan = L.imageOverlay(api(cfg.overlay.url), cfg.overlay.bounds, { pane: 'planPane', opacity: 0.7, interactive: false, alt: 'Site plan' }).addTo(map);
      $('overlay-box').hidden = false;
      $('overlay-opacity').addEventListener('input', function (e) { plan.setOpacity(e.target.value / 100); });
      window.pdrnavConsole.overlay = plan;
    }
    function mark(latlng) {
      var name = markFor, x = latlng.lng, y = latlng.lat;
      endMark();
      var m = L.marker(latlng, { icon: L.divIcon({ className: 'pdr-mark', html: '✛', iconSize: [22, 22] }), interactive: false }).addTo(map);
      setTimeout(function () { m.remove(); }, 5000);
      command({ walker: name, mark: [x, y] }, name + ' marked at ' + x.toFixed(1) + ', ' + y.toFixed(1) + ' m');
    }
    map.on('click', function (e) { if (markFor) mark(e.latlng); });
    // Without a pointer: Enter on the focused map marks its centre.
    map.getContainer().addEventListener('keydown', function (e) {
      if (markFor && e.key === 'Enter') { e.preventDefault(); mark(map.getCenter()); }
    });
    map.on('dragstart', function () { if (followed) setFollow(null); });
    map.on('moveend zoomend resize', function () { declutterDue = true; });
    document.addEventListener('keydown', function (e) { if (e.key === 'Escape' && markFor) endMark(); });
    $('fit-all').addEventListener('click', fitAll);
    [].forEach.call(document.querySelectorAll('button.export'), function (b) {
      b.addEventListener('click', function () { exportTracks(b.dataset.ext); });
    });
    connect();
    requestAnimationFrame(frame);
  }

  function loadConfig() {
    fetch(api('/api/config'), { headers: headers() }).then(function (r) {
      if (!r.ok) return errorText(r).then(function (t) { throw new Error(r.status + ': ' + t); });
      return r.json();
    }).then(start, function (e) {
      var b = $('banner');
      b.textContent = 'Cannot reach the console (' + e.message + '): retrying…';
      b.hidden = false;
      setTimeout(loadConfig, 3000);
    });
  }

  // Hooks for the browser test and the benchmark (tests/browser).
  window.pdrnavConsole = {
    walkers: function () {
      var o = {};
      walkers.forEach(function (w) {
        var s = w.status || {};
        var p = position(w);
        o[w.name] = {
          points: w.track.n,
          color: w.color,
          drawnColor: w.track.color,
          grey: w.grey,
          label: [w.whoEl.textContent, w.ageEl.textContent, w.whatEl.textContent].join(' '),
          context: s.context == null ? null : s.context,
          context_automatic: s.context_automatic == null ? null : s.context_automatic,
          x: p ? p.x : null,
          y: p ? p.y : null,
          visible: w.visible,
          last: w.lastPoint ? w.lastPoint.slice(0, 3) : null
        };
      });
      return o;
    },
    track: function (name) {
      var w = walkers.get(name);
      if (!w) return null;
      var out = [];
      for (var i = 0; i < w.track.n; i++) out.push([w.track.xy[2 * i], w.track.xy[2 * i + 1]]);
      return out;
    },
    stats: function () {
      var f = frameTimes.summary(), l = latencies.summary();
      return { frames: f.count, frame_ms: { p50: f.p50, p99: f.p99, max: f.max }, latency_ms: l };
    },
    resetStats: function () { frameTimes.clear(); latencies.clear(); },
    get connected() { return connected; },
    get snapshots() { return snapshots; },
    get lastSnapshot() { return lastSnapshot; },
    get map() { return map; },
    exportTracks: exportTracks
  };

  loadConfig();
})();
