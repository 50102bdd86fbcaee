// rotviz's one-file viewer: the figure drawn by the WebAssembly viewer as SVG, orbited,
// zoomed and scrubbed here. The URL fragment `#t=2&azimuth=40&elevation=25&zoom=1` opens it
// at that instant and view (`controls=0` hides the controls, `play=1` starts playing); the
// page's API is `window.rotviz`: view(az, el[, zoom]), seek(t), play(), pause(), state(),
// save() (downloads the view as a PNG), png() (the same, base64), orbitFps(frames).
"use strict";
// One viewer a page, on the elements of viewer.html's #rotviz. `wasm` and `scene` are bytes;
// `fonts` the typefaces the scene can show, [index, bytes] pairs (the module carries none);
// `rotviz.load(text)` swaps the scene (the playground on `rotviz serve` does, as you type).
async function rotvizViewer(wasm, scene, start, fonts) {
  const root = document.getElementById("rotviz");
  const figure = document.getElementById("figure");
  const caption = document.getElementById("caption");
  const slider = document.getElementById("time");
  const clock = document.getElementById("clock");
  const playButton = document.getElementById("play");
  const speedSelect = document.getElementById("speed");
  const fail = (message) => {
    const box = document.getElementById("error");
    box.textContent = message;
    box.style.display = "block";
    root.dataset.error = message;
  };
  try {
    const started = performance.now();
    // Compiled at once where the browser allows it (the current ones do at this size, under
    // Chromium's 8 MB bound for the main thread): no asynchronous compile to wait for, during
    // which headless Chromium's virtual time runs out; else asynchronously.
    let instance;
    try {
      instance = new WebAssembly.Instance(new WebAssembly.Module(wasm), {});
    } catch {
      ({ instance } = await WebAssembly.instantiate(wasm, {}));
    }
    const w = instance.exports;
    const memory = () => new Uint8Array(w.memory.buffer);
    const decoder = new TextDecoder();
    const text = (n) => decoder.decode(memory().subarray(w.rotviz_out_ptr(), w.rotviz_out_ptr() + n));
    // The typefaces the SVG names (the same files as the CLI's), to the viewer, which lays
    // text out in them, and to the document, which draws it.
    for (const [i, data] of fonts) {
      const at = w.rotviz_alloc(data.length);
      memory().set(data, at);
      w.rotviz_provide_font(i, at, data.length);
      w.rotviz_free(at, data.length);
      const face = new FontFace(text(w.rotviz_font_family(i)), data.slice().buffer);
      await face.load();
      document.fonts.add(face);
    }
    // A scene's TOML into the viewer: "" when it loads, else its error (line and column).
    const read = (bytes) => {
      const at = w.rotviz_alloc(bytes.length);
      memory().set(bytes, at);
      const error = w.rotviz_load(at, bytes.length);
      w.rotviz_free(at, bytes.length);
      return error ? text(error) : "";
    };
    const error = read(scene);
    if (error) {
      fail(error);
      return;
    }
    let duration = w.rotviz_duration();
    let fps = w.rotviz_fps();
    let home = { azimuth: w.rotviz_home_azimuth(), elevation: w.rotviz_home_elevation(), zoom: 1 };
    const view = { ...home };
    let t = 0, playing = false, speed = 1, last = null, pending = false;
    const fragment = new URLSearchParams(location.hash.slice(1));
    const number = (key, fallback) => {
      const v = parseFloat(fragment.get(key));
      return Number.isFinite(v) ? v : fallback;
    };
    t = Math.min(Math.max(number("t", start), 0), duration);
    view.azimuth = number("azimuth", view.azimuth);
    view.elevation = number("elevation", view.elevation);
    view.zoom = number("zoom", view.zoom);
    if (fragment.get("controls") === "0") {
      document.getElementById("controls").classList.add("hidden");
      caption.classList.add("hidden");
    }

    const draw = () => {
      pending = false;
      const width = Math.max(16, Math.round(figure.clientWidth));
      const height = Math.max(16, Math.round(figure.clientHeight));
      figure.innerHTML = text(w.rotviz_draw(t, view.azimuth, view.elevation, view.zoom, width, height));
      const said = text(w.rotviz_caption(t));
      caption.textContent = said;
      clock.textContent = `t = ${t.toFixed(2)} s`;
      slider.value = String(Math.round((1000 * t) / Math.max(duration, 1e-9)));
      root.dataset.t = String(t);
      root.dataset.azimuth = String(view.azimuth);
      root.dataset.elevation = String(view.elevation);
      root.dataset.zoom = String(view.zoom);
    };
    const redraw = () => {
      if (!pending) {
        pending = true;
        requestAnimationFrame(draw);
      }
    };
    const seek = (to) => {
      t = Math.min(Math.max(to, 0), duration);
      redraw();
    };
    const setView = (azimuth, elevation, zoom) => {
      view.azimuth = ((azimuth % 360) + 540) % 360 - 180;
      view.elevation = Math.min(Math.max(elevation, -89), 89);
      if (zoom !== undefined) view.zoom = Math.min(Math.max(zoom, 0.1), 20);
      redraw();
    };
    const tick = (now) => {
      if (!playing) return;
      if (last !== null) {
        t += ((now - last) / 1000) * speed;
        if (t > duration) t = 0;
      }
      last = now;
      draw();
      requestAnimationFrame(tick);
    };
    const play = () => {
      if (playing) return;
      playing = true;
      last = null;
      playButton.textContent = "⏸";
      requestAnimationFrame(tick);
    };
    const pause = () => {
      playing = false;
      playButton.textContent = "▶";
    };

    // Drag to orbit: the figure turns with the pointer (dragging right brings the figure's
    // left side forward, as turning a model by hand), up and down tilt it.
    const pointers = new Map();
    let pinch = null;
    figure.addEventListener("pointerdown", (e) => {
      figure.setPointerCapture(e.pointerId);
      pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
      figure.classList.add("dragging");
    });
    figure.addEventListener("pointermove", (e) => {
      const before = pointers.get(e.pointerId);
      if (!before) return;
      const now = { x: e.clientX, y: e.clientY };
      pointers.set(e.pointerId, now);
      if (pointers.size === 2) {
        const [a, b] = [...pointers.values()];
        const d = Math.hypot(a.x - b.x, a.y - b.y);
        if (pinch) setView(view.azimuth, view.elevation, view.zoom * (d / pinch));
        pinch = d;
        return;
      }
      setView(view.azimuth - 0.4 * (now.x - before.x), view.elevation + 0.3 * (now.y - before.y));
    });
    const release = (e) => {
      pointers.delete(e.pointerId);
      pinch = null;
      if (pointers.size === 0) figure.classList.remove("dragging");
    };
    figure.addEventListener("pointerup", release);
    figure.addEventListener("pointercancel", release);
    figure.addEventListener("wheel", (e) => {
      e.preventDefault();
      setView(view.azimuth, view.elevation, view.zoom * Math.exp(-0.0015 * e.deltaY));
    }, { passive: false });
    slider.addEventListener("input", () => seek((Number(slider.value) / 1000) * duration));
    playButton.addEventListener("click", () => (playing ? pause() : play()));
    speedSelect.addEventListener("change", () => (speed = Number(speedSelect.value)));
    document.getElementById("reset").addEventListener("click", () => setView(home.azimuth, home.elevation, 1));
    document.getElementById("save").addEventListener("click", () => save());
    document.addEventListener("keydown", (e) => {
      const step = 1 / Math.max(fps, 1);
      const keys = {
        " ": () => (playing ? pause() : play()),
        ArrowLeft: () => seek(t - step),
        ArrowRight: () => seek(t + step),
        ArrowUp: () => setView(view.azimuth, view.elevation + 5),
        ArrowDown: () => setView(view.azimuth, view.elevation - 5),
        "0": () => setView(home.azimuth, home.elevation, 1),
      };
      if (keys[e.key]) {
        e.preventDefault();
        keys[e.key]();
      }
    });
    window.addEventListener("resize", redraw);

    // The current view as a PNG: the SVG drawn onto a canvas (its fonts are the page's).
    const png = () =>
      new Promise((resolve, reject) => {
        const svg = figure.querySelector("svg");
        const image = new Image();
        const url = URL.createObjectURL(new Blob([svg.outerHTML], { type: "image/svg+xml" }));
        image.onerror = () => reject(new Error("the SVG did not load as an image"));
        image.onload = () => {
          const canvas = document.createElement("canvas");
          canvas.width = svg.width.baseVal.value;
          canvas.height = svg.height.baseVal.value;
          canvas.getContext("2d").drawImage(image, 0, 0);
          URL.revokeObjectURL(url);
          canvas.toBlob(resolve, "image/png");
        };
        image.src = url;
      });
    const save = () =>
      png().then((blob) => {
        const a = document.createElement("a");
        a.href = URL.createObjectURL(blob);
        a.download = `${document.title.split(" — ")[0]} t=${t.toFixed(2)}.png`;
        a.click();
      });
    // Orbiting speed: `frames` animation frames, each turned a degree and drawn (frames/s).
    const orbitFps = (frames) =>
      new Promise((resolve) => {
        let left = frames, first = null;
        const step = (now) => {
          if (first === null) first = now;
          if (left-- === 0) {
            resolve((1000 * frames) / (now - first));
            return;
          }
          view.azimuth += 1;
          draw();
          requestAnimationFrame(step);
        };
        requestAnimationFrame(step);
      });

    window.rotviz = {
      backend: "svg",
      view: (azimuth, elevation, zoom) => setView(azimuth, elevation, zoom),
      seek,
      play,
      pause,
      save,
      // The view as a PNG, base64 (what "save PNG" downloads).
      png: () =>
        png()
          .then((blob) => blob.arrayBuffer())
          .then((buffer) => {
            const bytes = new Uint8Array(buffer);
            let binary = "";
            for (let i = 0; i < bytes.length; i += 0x8000) {
              binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
            }
            return btoa(binary);
          }),
      orbitFps,
      state: () => ({ t, ...view, playing, speed, duration }),
      // Another scene (TOML text): "" when it loads and is drawn, else its error, the figure
      // kept as it was. A new scene's own view is taken up; the time is kept within it.
      load: (toml) => {
        const error = read(new TextEncoder().encode(toml));
        if (error) return error;
        const before = home;
        duration = w.rotviz_duration();
        fps = w.rotviz_fps();
        home = { azimuth: w.rotviz_home_azimuth(), elevation: w.rotviz_home_elevation(), zoom: 1 };
        if (home.azimuth !== before.azimuth || home.elevation !== before.elevation) {
          Object.assign(view, home);
        }
        t = Math.min(t, duration);
        draw();
        return "";
      },
    };
    draw();
    root.dataset.firstFrameMs = String(Math.round(performance.now() - started));
    root.dataset.ready = "1";
    if (fragment.get("play") === "1") play();
  } catch (e) {
    fail(`rotviz: the viewer failed: ${e}`);
  }
}

// The one-file page carries the viewer and the fonts its scene shows (deflated: the browser
// inflates them) and the scene inline.
if (typeof ROTVIZ_WASM !== "undefined") {
  const bytes = (b64) => Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
  const inflate = async (deflated) => {
    const stream = new Blob([deflated]).stream().pipeThrough(new DecompressionStream("deflate"));
    return new Uint8Array(await new Response(stream).arrayBuffer());
  };
  inflate(bytes(ROTVIZ_WASM)).then(
    (parts) => {
      const wasm = parts.subarray(0, ROTVIZ_WASM_LENGTH);
      let at = ROTVIZ_WASM_LENGTH;
      const fonts = ROTVIZ_FONTS.map(([i, length]) => [i, parts.subarray(at, (at += length))]);
      return rotvizViewer(wasm, bytes(ROTVIZ_SCENE), ROTVIZ_START, fonts);
    },
    (e) => {
      const box = document.getElementById("error");
      box.textContent = `rotviz: the viewer could not be inflated: ${e}`;
      box.style.display = "block";
      document.getElementById("rotviz").dataset.error = box.textContent;
    },
  );
}
