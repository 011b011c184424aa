//! The browser build end to end, in headless Chromium over the DevTools protocol: the site
//! that `web/build` writes is served from 127.0.0.1, and the test checks that the page loads
//! without a panic or console error, that the canvas shows the editor, that a click in the
//! domain view adds a control point (read back through `window.blossom.document()`), that
//! `#scene=theorem11-morgan-scott&workspace=triangles` opens that scene in the triangles
//! workspace, that `#lesson=02-…` starts a lesson from the files built into the page, that a
//! bad file handed to the page or chosen in File ▸ Open's file picker shows its error and
//! changes nothing while a good one opens, that Save and every export download a file, that
//! a long exact dimension keeps the page drawing, and that autosave is offered back after a
//! reload. All of that runs on WebGL2, the fallback, as this browser has no WebGPU adapter.
//! Then a second browser that has one (SwiftShader's, see [`WEBGPU_FLAGS`]): the editor draws
//! on WebGPU, the same picture, and the drag, the click and the teapot's orbit run again
//! there; `&renderer=webgl2` asks for WebGL2 alone. Each step
//! is a function below, in the order they run.
//!
//! It runs when `BLOSSOM_WEB_SITE` names the built site (`.ci/run` builds it and sets it) and
//! Chromium is installed; otherwise it says so and passes. Chromium draws WebGL2 through
//! SwiftShader here, and WebGPU through Dawn on SwiftShader.

use serde_json::{Value, json};
use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A static file server for `root` on an ephemeral port of 127.0.0.1.
fn serve(root: PathBuf) -> u16 {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    std::thread::spawn(move || {
        for stream in listener.incoming().flatten() {
            let root = root.clone();
            std::thread::spawn(move || answer(stream, &root));
        }
    });
    port
}

fn answer(mut stream: TcpStream, root: &Path) {
    let mut reader = BufReader::new(stream.try_clone().unwrap());
    let mut line = String::new();
    if reader.read_line(&mut line).is_err() {
        return;
    }
    loop {
        let mut h = String::new();
        if reader.read_line(&mut h).map_or(true, |n| n == 0) || h == "\r\n" {
            break;
        }
    }
    let path = line.split_whitespace().nth(1).unwrap_or("/");
    let path = path.split(['?', '#']).next().unwrap_or("/");
    let rel = if path == "/" {
        "index.html"
    } else {
        path.trim_start_matches('/')
    };
    let file = root.join(rel);
    let (status, body) = match (rel.contains(".."), std::fs::read(&file)) {
        (false, Ok(b)) => ("200 OK", b),
        _ => ("404 Not Found", b"not found".to_vec()),
    };
    let mime = match file.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js") => "text/javascript",
        Some("wasm") => "application/wasm",
        Some("json") => "application/json",
        _ => "application/octet-stream",
    };
    let head = format!(
        "HTTP/1.1 {status}\r\nContent-Type: {mime}\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    let _ = stream.write_all(head.as_bytes());
    let _ = stream.write_all(&body);
}

/// Headless Chromium driven over the DevTools protocol.
struct Browser {
    child: Child,
    ws: tungstenite::WebSocket<tungstenite::stream::MaybeTlsStream<TcpStream>>,
    next: u64,
    /// Console errors and uncaught exceptions seen so far.
    errors: Vec<String>,
    _profile: PathBuf,
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_dir_all(&self._profile);
    }
}

fn chromium() -> Option<PathBuf> {
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .find_map(|n| {
            std::env::var_os("PATH")?
                .to_str()?
                .split(':')
                .map(|d| Path::new(d).join(n))
                .find(|p| p.is_file())
        })
}

impl Browser {
    /// Starts Chromium with `extra` flags; `name` keeps its profile apart from another one's.
    fn launch(exe: &Path, name: &str, extra: &[&str]) -> Browser {
        let profile =
            std::env::temp_dir().join(format!("blossom-chromium-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&profile);
        std::fs::create_dir_all(&profile).unwrap();
        let child = Command::new(exe)
            .args([
                "--headless=new",
                "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader",
                "--ignore-gpu-blocklist",
                "--no-sandbox",
                "--no-first-run",
                "--window-size=1280,800",
                "--remote-debugging-port=0",
            ])
            .args(extra)
            .arg(format!("--user-data-dir={}", profile.display()))
            .arg("about:blank")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromium starts");
        let port_file = profile.join("DevToolsActivePort");
        let t0 = Instant::now();
        let (port, browser_path) = loop {
            let text = std::fs::read_to_string(&port_file).unwrap_or_default();
            let mut lines = text.lines();
            if let (Some(p), Some(path)) = (lines.next(), lines.next())
                && let Ok(p) = p.trim().parse::<u16>()
            {
                break (p, path.trim().to_string());
            }
            assert!(
                t0.elapsed() < Duration::from_secs(60),
                "chromium did not open its port"
            );
            std::thread::sleep(Duration::from_millis(100));
        };
        // The page target, found through the browser's own socket.
        let (mut bws, _) = tungstenite::connect(format!("ws://127.0.0.1:{port}{browser_path}"))
            .expect("the browser's DevTools socket");
        bws.send(tungstenite::Message::text(
            json!({"id": 1, "method": "Target.getTargets"}).to_string(),
        ))
        .unwrap();
        let target = loop {
            let m = bws.read().unwrap();
            let v: Value =
                serde_json::from_str(m.to_text().unwrap_or("null")).unwrap_or(Value::Null);
            if v["id"] == 1 {
                break v["result"]["targetInfos"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .find(|t| t["type"] == "page")
                    .and_then(|t| t["targetId"].as_str())
                    .expect("a page target")
                    .to_string();
            }
        };
        drop(bws);
        let url = format!("ws://127.0.0.1:{port}/devtools/page/{target}");
        let (ws, _) = tungstenite::connect(url).expect("the DevTools socket");
        let mut b = Browser {
            child,
            ws,
            next: 0,
            errors: Vec::new(),
            _profile: profile,
        };
        b.call("Runtime.enable", json!({}));
        b.call("Page.enable", json!({}));
        b
    }

    fn call(&mut self, method: &str, params: Value) -> Value {
        self.next += 1;
        let id = self.next;
        let msg = json!({"id": id, "method": method, "params": params}).to_string();
        self.ws.send(tungstenite::Message::text(msg)).unwrap();
        loop {
            let m = self.ws.read().expect("a DevTools message");
            let Ok(text) = m.to_text() else { continue };
            let v: Value = serde_json::from_str(text).unwrap_or(Value::Null);
            if v["id"] == id {
                assert!(v.get("error").is_none(), "{method}: {v}");
                return v["result"].clone();
            }
            match v["method"].as_str() {
                Some("Runtime.exceptionThrown") => self
                    .errors
                    .push(v["params"]["exceptionDetails"].to_string()),
                Some("Runtime.consoleAPICalled") if v["params"]["type"] == "error" => {
                    self.errors.push(v["params"]["args"].to_string())
                }
                _ => {}
            }
        }
    }

    fn eval(&mut self, expr: &str) -> Value {
        let r = self.call(
            "Runtime.evaluate",
            json!({"expression": expr, "returnByValue": true, "awaitPromise": true}),
        );
        r["result"]["value"].clone()
    }

    fn wait_for(&mut self, expr: &str, secs: u64) {
        let t0 = Instant::now();
        while self.eval(expr) != json!(true) {
            assert!(
                t0.elapsed() < Duration::from_secs(secs),
                "waited {secs} s for {expr}; console errors: {:?}",
                self.errors
            );
            std::thread::sleep(Duration::from_millis(250));
        }
    }

    fn document(&mut self) -> Value {
        let text = self.eval("window.blossom.document()");
        serde_json::from_str(text.as_str().unwrap_or("null")).unwrap_or(Value::Null)
    }

    fn open(&mut self, url: &str) {
        self.call("Page.navigate", json!({"url": url}));
        self.wait_for(
            "!!(window.blossom && window.blossom.firstFrameMs() > 0 && window.blossom.document().length > 0)",
            120,
        );
    }

    fn click(&mut self, x: f64, y: f64) {
        for (kind, buttons) in [("mouseMoved", 0), ("mousePressed", 1), ("mouseReleased", 0)] {
            self.call(
                "Input.dispatchMouseEvent",
                json!({"type": kind, "x": x, "y": y, "button": if kind == "mouseMoved" { "none" } else { "left" },
                       "buttons": buttons, "clickCount": 1}),
            );
            std::thread::sleep(Duration::from_millis(150));
        }
    }

    /// Presses and releases a key (`key` as the DOM names it, with its key code).
    fn key(&mut self, key: &str, code: u32) {
        for kind in ["keyDown", "keyUp"] {
            self.call(
                "Input.dispatchKeyEvent",
                json!({"type": kind, "key": key, "code": key, "windowsVirtualKeyCode": code,
                       "nativeVirtualKeyCode": code}),
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// Presses and releases `key` (the DOM's `key` and `code`, with its key code) with Ctrl
    /// held, as a user types a shortcut.
    fn ctrl_key(&mut self, key: &str, code: &str, key_code: u32) {
        for kind in ["keyDown", "keyUp"] {
            self.call(
                "Input.dispatchKeyEvent",
                json!({"type": kind, "key": key, "code": code, "modifiers": 2,
                       "windowsVirtualKeyCode": key_code, "nativeVirtualKeyCode": key_code}),
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// Chooses `path` in the page's file picker, the `<input type=file>` that File ▸ Open puts
    /// up, as the user would in the browser's dialog (which is intercepted, see
    /// `Page.setInterceptFileChooserDialog`).
    fn choose_file(&mut self, path: &Path) {
        self.wait_for("document.querySelector('input[type=file]') !== null", 20);
        let root = self.call("DOM.getDocument", json!({"depth": 0}));
        let node = self.call(
            "DOM.querySelector",
            json!({"nodeId": root["root"]["nodeId"], "selector": "input[type=file]"}),
        );
        self.call(
            "DOM.setFileInputFiles",
            json!({"files": [path.display().to_string()], "nodeId": node["nodeId"]}),
        );
        // The picker goes away once the file is read.
        self.wait_for("document.querySelector('input[type=file]') === null", 20);
    }

    /// Drags with the left button from `a` to `b` in 40 steps and returns the editor's CPU
    /// frame times meanwhile (`window.blossom.frames()`).
    fn drag_frames(&mut self, a: (f64, f64), b: (f64, f64)) -> Value {
        let ev = |kind: &str, p: (f64, f64), buttons: u32| json!({"type": kind, "x": p.0, "y": p.1, "button": "left", "buttons": buttons, "clickCount": 1});
        self.call("Input.dispatchMouseEvent", ev("mouseMoved", a, 0));
        self.call("Input.dispatchMouseEvent", ev("mousePressed", a, 1));
        std::thread::sleep(Duration::from_millis(100));
        self.eval("window.blossom.framesReset()");
        for k in 1..=40 {
            let t = k as f64 / 40.0;
            let p = (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
            self.call("Input.dispatchMouseEvent", ev("mouseMoved", p, 1));
            std::thread::sleep(Duration::from_millis(30));
        }
        let stats = self.eval("window.blossom.frames()");
        self.call("Input.dispatchMouseEvent", ev("mouseReleased", b, 0));
        std::thread::sleep(Duration::from_millis(200));
        serde_json::from_str(stats.as_str().unwrap_or("null")).unwrap_or(Value::Null)
    }

    fn screenshot(&mut self) -> blossom_render::RgbaImage {
        let r = self.call("Page.captureScreenshot", json!({"format": "png"}));
        let b64 = r["data"].as_str().unwrap();
        use base64::Engine;
        let png = base64::engine::general_purpose::STANDARD
            .decode(b64)
            .unwrap();
        blossom_render::RgbaImage::decode_png(&png).unwrap()
    }
}

#[test]
fn the_editor_runs_in_headless_chromium() {
    let Some(site) = std::env::var_os("BLOSSOM_WEB_SITE").map(PathBuf::from) else {
        eprintln!(
            "BLOSSOM_WEB_SITE is not set: run web/build and set it to target/web to run this test"
        );
        return;
    };
    assert!(
        site.join("index.html").is_file(),
        "BLOSSOM_WEB_SITE={} holds no built site (run web/build)",
        site.display()
    );
    let exe = chromium().expect("BLOSSOM_WEB_SITE is set but no chromium is installed");
    let port = serve(site);
    let base = format!("http://127.0.0.1:{port}");
    let mut s = Site {
        b: Browser::launch(&exe, "webgl2", &[]),
        base,
        out: PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../target/web-test"),
        w: 0,
        h: 0,
        webgl2_frame: None,
    };
    std::fs::create_dir_all(&s.out).unwrap();
    let doc = default_scene_draws(&mut s);
    drag_and_click_edit_the_curve(&mut s, &doc);
    teapot_orbits(&mut s);
    address_opens_a_scene_in_its_workspace(&mut s);
    guarded_edges_are_drawn(&mut s);
    long_dimension_keeps_the_page_drawing(&mut s);
    lesson_from_the_address(&mut s);
    bad_file_is_refused(&mut s);
    save_and_exports_download(&mut s);
    file_picker_refuses_and_opens(&mut s);
    autosave_is_recovered(&mut s);
    let panics: Vec<&String> = s.b.errors.iter().filter(|e| !e.is_empty()).collect();
    assert!(panics.is_empty(), "console errors: {panics:?}");
    // A second browser that gives pages a WebGPU adapter: Dawn on SwiftShader's Vulkan.
    s.b = Browser::launch(&exe, "webgpu", WEBGPU_FLAGS);
    let doc = webgpu_draws_the_editor(&mut s);
    drag_and_click_edit_the_curve(&mut s, &doc);
    teapot_orbits(&mut s);
    webgl2_on_request(&mut s);
    let panics: Vec<&String> = s.b.errors.iter().filter(|e| !e.is_empty()).collect();
    assert!(panics.is_empty(), "console errors on WebGPU: {panics:?}");
}

/// Chromium's flags for a WebGPU adapter without a GPU: WebGPU (still behind a flag on
/// Linux), drawn by Dawn on SwiftShader's Vulkan, whose canvases headless Chromium can show.
const WEBGPU_FLAGS: &[&str] = &[
    "--enable-unsafe-webgpu",
    "--enable-features=Vulkan",
    "--use-vulkan=swiftshader",
    "--use-webgpu-adapter=swiftshader",
];

/// Checks that a picture of the page shows the default scene: not blank, and the shaded
/// surface's blue in the 3-D view (the right half).
fn assert_default_scene(shot: &blossom_render::RgbaImage, what: &str) {
    let (w, h) = (shot.width(), shot.height());
    let mut colours = std::collections::HashSet::new();
    for y in (0..h).step_by(4) {
        for x in (0..w).step_by(4) {
            colours.insert(shot.pixel(x, y));
        }
    }
    assert!(
        colours.len() > 200,
        "{what}: the canvas looks blank: {} colours",
        colours.len()
    );
    let blue = (h / 4..3 * h / 4)
        .flat_map(|y| (w / 2..w).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let [r, g, bl, _] = shot.pixel(x, y);
            bl > 150 && bl > r + 40 && bl > g
        })
        .count();
    assert!(
        blue > 2000,
        "{what}: no shaded surface in the 3-D view ({blue} blue pixels)"
    );
}

/// The page under test: the browser, the site's address, where screenshots go, and the
/// size of the page's picture in pixels (from the first screenshot).
struct Site {
    b: Browser,
    base: String,
    out: PathBuf,
    w: u32,
    h: u32,
    /// The default scene's frame as WebGL2 drew it, read back ([`captured_frame`]).
    webgl2_frame: Option<blossom_render::RgbaImage>,
}

/// The default scene loads and draws: the document holds its curve, the canvas is not blank,
/// and the 3-D view shows the shaded surface. Returns the document.
fn default_scene_draws(s: &mut Site) -> Value {
    let (b, base, out) = (&mut s.b, &s.base, &s.out);
    b.open(&format!("{base}/index.html"));
    let first = b.eval("window.blossom.firstFrameMs()");
    eprintln!("browser: first frame after {first} ms");
    let doc = b.document();
    assert_eq!(
        doc["curves"][0]["object"]["points"]
            .as_array()
            .map(Vec::len),
        Some(4)
    );
    std::thread::sleep(Duration::from_secs(2));
    let shot = b.screenshot();
    shot.save_png(out.join("default.png")).unwrap();
    let (w, h) = (shot.width(), shot.height());
    assert_default_scene(&shot, "WebGL2");
    // No WebGPU adapter in this browser: the page fell back to WebGL2.
    assert_eq!(b.eval("window.blossom.renderer()"), json!("WebGL2"));
    let frame = captured_frame(b);
    frame.save_png(out.join("webgl2-frame.png")).unwrap();
    s.webgl2_frame = Some(frame);
    (s.w, s.h) = (w, h);
    doc
}

/// Dragging k0 in the domain view moves it (with the frame times meanwhile), and a click adds a
/// control point.
fn drag_and_click_edit_the_curve(s: &mut Site, doc: &Value) {
    let (w, h) = (s.w, s.h);
    let b = &mut s.b;
    let k0 = (0.3195 * w as f64, 0.683 * h as f64);
    let stats = b.drag_frames(k0, (k0.0 + 120.0, k0.1 - 150.0));
    let on = b.eval("window.blossom.renderer()");
    let on = on.as_str().unwrap_or("?");
    eprintln!("browser: {on}: dragging a domain point on the default scene: {stats}");
    let moved = b.document();
    assert_ne!(
        moved["curves"][0]["object"]["points"][0], doc["curves"][0]["object"]["points"][0],
        "the drag moved k0"
    );

    // A click in the domain view adds a control point to the curve.
    b.click(0.365 * w as f64, 0.42 * h as f64);
    b.wait_for(
        "JSON.parse(window.blossom.document()).curves[0].object.points.length === 5",
        20,
    );
}

/// Orbiting the FFD teapot (32 exact patches of degree 27), with the frame times.
fn teapot_orbits(s: &mut Site) {
    let (w, h) = (s.w, s.h);
    let (b, base) = (&mut s.b, &s.base);
    b.open(&format!(
        "{base}/index.html?teapot#scene=ffd-teapot&workspace=ffd"
    ));
    b.wait_for(
        "JSON.parse(window.blossom.document()).volumes.length === 1",
        30,
    );
    std::thread::sleep(Duration::from_secs(2));
    let c = (0.62 * w as f64, 0.5 * h as f64);
    let yaw = b.document()["view"]["camera"]["yaw"].clone();
    let stats = b.drag_frames(c, (c.0 + 200.0, c.1 + 60.0));
    let on = b.eval("window.blossom.renderer()");
    let on = on.as_str().unwrap_or("?");
    eprintln!("browser: {on}: orbiting the FFD teapot: {stats}");
    assert_ne!(
        b.document()["view"]["camera"]["yaw"],
        yaw,
        "the drag orbited the view"
    );
}

/// A scene and a workspace from the address.
fn address_opens_a_scene_in_its_workspace(s: &mut Site) {
    let (b, base, out) = (&mut s.b, &s.base, &s.out);
    b.open(&format!(
        "{base}/index.html?reload#scene=theorem11-morgan-scott&workspace=triangles"
    ));
    b.wait_for(
        "JSON.parse(window.blossom.document()).title.includes('Morgan')",
        30,
    );
    let doc = b.document();
    assert_eq!(doc["view"]["workspace"], "triangles");
    std::thread::sleep(Duration::from_secs(2));
    b.screenshot()
        .save_png(out.join("morgan-scott.png"))
        .unwrap();
}

/// The C² scene at hull slivers: the page draws the edges the guard joins only C¹ in their
/// magenta (`picture::triangles::C1_JOIN`, rgb(200, 40, 140)), as the window does.
fn guarded_edges_are_drawn(s: &mut Site) {
    let (b, base, out) = (&mut s.b, &s.base, &s.out);
    b.open(&format!(
        "{base}/index.html?guard#scene=farin-c2-hull-slivers&workspace=triangles"
    ));
    b.wait_for(
        "JSON.parse(window.blossom.document()).title.includes('hull slivers')",
        30,
    );
    std::thread::sleep(Duration::from_secs(3));
    let shot = b.screenshot();
    shot.save_png(out.join("c2-guard.png")).unwrap();
    let magenta = shot
        .as_raw()
        .chunks_exact(4)
        .filter(|p| p[0].abs_diff(200) < 40 && p[1].abs_diff(40) < 40 && p[2].abs_diff(140) < 40)
        .count();
    eprintln!("browser: the C² guard's edges: {magenta} magenta pixels");
    assert!(
        magenta > 100,
        "no edges joined C¹ drawn ({magenta} magenta pixels)"
    );
}

/// A long exact dimension (S_12^10 on a Clough–Tocher split whose inner vertex has
/// binary-float coordinates, taken exactly: rational elimination with long integers, a
/// second or more in the page) is computed in slices between frames: the page keeps
/// drawing, and no frame takes the whole computation. A slice is a quarter of the time
/// between frames, 8 to 50 ms: under software WebGL a frame can take a second, and the
/// computation then runs in 50 ms slices (some 16 frames here on a busy two-core
/// machine), so the bounds are relative to its duration.
fn long_dimension_keeps_the_page_drawing(s: &mut Site) {
    let (b, out) = (&mut s.b, &s.out);
    let long = json!({
        "version": 1,
        "title": "long dimension",
        "triangulations": [{
            "points": [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.3, 0.35]],
            "triangles": [[0, 1, 3], [1, 2, 3], [2, 0, 3]],
            "values": [0.0, 0.5, 1.0, 0.25],
            "degree": 12,
            "smoothness": 10
        }],
        "view": {"workspace": "triangles"}
    });
    b.eval("window.blossom.framesReset()");
    let t0 = Instant::now();
    b.eval(&format!(
        "window.blossom.open('long.json', {})",
        serde_json::to_string(&long.to_string()).unwrap()
    ));
    b.wait_for("window.blossom.busy()", 20);
    b.wait_for("!window.blossom.busy()", 400);
    let took_ms = t0.elapsed().as_secs_f64() * 1e3;
    let stats: Value =
        serde_json::from_str(b.eval("window.blossom.frames()").as_str().unwrap()).unwrap();
    eprintln!(
        "frames while the exact dimension of S_12^10 was computed ({took_ms:.0} ms): {stats}"
    );
    assert!(
        stats["frames"].as_u64().unwrap_or(0) >= 5,
        "the page stopped drawing: {stats}"
    );
    assert!(
        stats["max_ms"].as_f64().unwrap_or(f64::INFINITY) < (0.25 * took_ms).max(250.0),
        "a frame took the whole computation ({took_ms:.0} ms): {stats}"
    );
    b.screenshot()
        .save_png(out.join("long-dimension.png"))
        .unwrap();
}

/// A lesson from the address, with its scene built into the page.
fn lesson_from_the_address(s: &mut Site) {
    let (b, base, out) = (&mut s.b, &s.base, &s.out);
    b.open(&format!(
        "{base}/index.html?lesson#lesson=02-lasser-example1"
    ));
    b.wait_for(
        "JSON.parse(window.blossom.document()).title.includes('Example 1')",
        30,
    );
    std::thread::sleep(Duration::from_secs(2));
    b.screenshot().save_png(out.join("lesson.png")).unwrap();
}

/// A bad file handed to the page: the error is shown and the document stays.
fn bad_file_is_refused(s: &mut Site) {
    let b = &mut s.b;
    let before = b.document();
    b.eval("window.blossom.open('broken.json', '{\"version\": 1, \"surfaces\": 3}')");
    b.wait_for("window.blossom.message().includes('broken.json')", 20);
    let msg = b.eval("window.blossom.message()");
    assert!(msg.as_str().unwrap().contains("could not open"), "{msg}");
    assert_eq!(b.document(), before);
}

/// Save and every export download a file: the page records each download's name and
/// size (the blob handed to the anchor the editor clicks).
fn save_and_exports_download(s: &mut Site) {
    let b = &mut s.b;
    b.eval(
        "window.__downloads = []; const made = URL.createObjectURL; \
         URL.createObjectURL = (blob) => { window.__size = blob.size; return made(blob); }; \
         HTMLAnchorElement.prototype.click = function () { \
           window.__downloads.push([this.download, window.__size]); };",
    );
    for (k, name) in [
        "scene.json",
        "view.png",
        "view.svg",
        "surface.step",
        "surface.igs",
        "teaching.gif",
    ]
    .iter()
    .enumerate()
    {
        b.eval(&format!("window.blossom.download('{name}')"));
        b.wait_for(&format!("window.__downloads.length > {k}"), 60);
        let got = b.eval(&format!("JSON.stringify(window.__downloads[{k}])"));
        let got: Value = serde_json::from_str(got.as_str().unwrap()).unwrap();
        assert_eq!(got[0], *name, "{got}");
        assert!(got[1].as_u64().unwrap_or(0) > 100, "{name}: {got}");
        b.wait_for(
            &format!("window.blossom.message().includes('downloaded {name}')"),
            20,
        );
    }
}

/// File ▸ Open (Ctrl+O) through the browser's file picker: a bad file is refused with its
/// name and the document stays; a good one opens.
fn file_picker_refuses_and_opens(s: &mut Site) {
    let (b, base, out) = (&mut s.b, &s.base, &s.out);
    let files = std::env::temp_dir().join(format!("blossom-upload-{}", std::process::id()));
    std::fs::create_dir_all(&files).unwrap();
    let bad = files.join("upload-bad.json");
    std::fs::write(&bad, r#"{"version": 1, "curves": [{"object": 5}]}"#).unwrap();
    let good = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/bspline-surface.json")
        .canonicalize()
        .unwrap();
    let title: Value = serde_json::from_str(&std::fs::read_to_string(&good).unwrap()).unwrap();
    let title = title["title"].as_str().unwrap().to_string();
    b.open(&format!("{base}/index.html?upload"));
    b.call(
        "Page.setInterceptFileChooserDialog",
        json!({"enabled": true}),
    );
    let before = b.document();
    b.ctrl_key("o", "KeyO", 79);
    b.choose_file(&bad);
    b.wait_for("window.blossom.message().includes('upload-bad.json')", 20);
    let msg = b.eval("window.blossom.message()");
    assert!(msg.as_str().unwrap().contains("could not open"), "{msg}");
    assert_eq!(
        b.document(),
        before,
        "a refused file left the document as it was"
    );
    b.ctrl_key("o", "KeyO", 79);
    b.choose_file(&good);
    b.wait_for(
        &format!(
            "JSON.parse(window.blossom.document()).title === {}",
            serde_json::to_string(&title).unwrap()
        ),
        20,
    );
    std::thread::sleep(Duration::from_secs(1));
    b.screenshot().save_png(out.join("upload.png")).unwrap();
    let _ = std::fs::remove_dir_all(&files);
}

/// Autosave and recovery: an edit of the default scene lands in the page's local storage
/// within the autosave interval (20 s); reloading the page offers it, and Enter (Recover)
/// brings the edit back.
fn autosave_is_recovered(s: &mut Site) {
    let (w, h) = (s.w, s.h);
    let (b, base) = (&mut s.b, &s.base);
    b.open(&format!("{base}/index.html"));
    b.eval("localStorage.clear()");
    b.click(0.365 * w as f64, 0.42 * h as f64);
    b.wait_for(
        "JSON.parse(window.blossom.document()).curves[0].object.points.length === 5",
        20,
    );
    b.wait_for("localStorage.getItem('blossom/recovery.json') !== null", 40);
    b.open(&format!("{base}/index.html?again"));
    assert_eq!(
        b.document()["curves"][0]["object"]["points"]
            .as_array()
            .map(Vec::len),
        Some(4),
        "a fresh page opens the default scene"
    );
    std::thread::sleep(Duration::from_secs(1));
    b.key("Enter", 13);
    b.wait_for(
        "JSON.parse(window.blossom.document()).curves[0].object.points.length === 5",
        20,
    );
}

/// `&renderer=webgl2` in the browser that has a WebGPU adapter: the page draws on WebGL2 alone.
fn webgl2_on_request(s: &mut Site) {
    let (b, base) = (&mut s.b, &s.base);
    b.open(&format!("{base}/index.html?webgl2#renderer=webgl2"));
    assert_eq!(b.eval("window.blossom.renderer()"), json!("WebGL2"));
    std::thread::sleep(Duration::from_secs(1));
    assert_default_scene(&captured_frame(b), "WebGL2 on request");
}

/// The frame the page drew, read back from the GPU by egui (`window.blossom.capture()`):
/// a page screenshot does not see a WebGPU canvas in headless Chromium.
fn captured_frame(b: &mut Browser) -> blossom_render::RgbaImage {
    b.eval("window.blossom.capture()");
    b.wait_for("window.blossom.captured().length > 0", 30);
    let b64 = b.eval(
        "(() => { const a = window.blossom.captured(); let s = ''; \
         for (let i = 0; i < a.length; i += 0x8000) \
           s += String.fromCharCode.apply(null, a.subarray(i, i + 0x8000)); \
         return btoa(s); })()",
    );
    use base64::Engine;
    let png = base64::engine::general_purpose::STANDARD
        .decode(b64.as_str().expect("the captured frame"))
        .unwrap();
    blossom_render::RgbaImage::decode_png(&png).unwrap()
}

/// Where the browser has a WebGPU adapter the page draws on WebGPU: its frame (read back from
/// the GPU) shows the default scene and agrees with WebGL2's in the 3-D view. Returns the
/// document.
fn webgpu_draws_the_editor(s: &mut Site) -> Value {
    let (b, base, out) = (&mut s.b, &s.base, &s.out);
    b.open(&format!("{base}/index.html"));
    assert_eq!(b.eval("window.blossom.renderer()"), json!("WebGPU"));
    eprintln!(
        "browser: WebGPU: first frame after {} ms",
        b.eval("window.blossom.firstFrameMs()")
    );
    std::thread::sleep(Duration::from_secs(2));
    let shot = captured_frame(b);
    shot.save_png(out.join("webgpu.png")).unwrap();
    assert_default_scene(&shot, "WebGPU");
    if let Some(gl) = &s.webgl2_frame {
        // The 3-D view (the right half, inside the view's margins; the inspector's timings
        // differ): the same pixels, but for a few on antialiased edges.
        assert_eq!((gl.width(), gl.height()), (shot.width(), shot.height()));
        let (w2, h2) = (shot.width(), shot.height());
        let region: Vec<(u32, u32)> = (h2 / 8..7 * h2 / 8)
            .flat_map(|y| (w2 * 2 / 3..w2 * 19 / 20).map(move |x| (x, y)))
            .collect();
        let differ = region
            .iter()
            .filter(|&&(x, y)| {
                let (a, c) = (gl.pixel(x, y), shot.pixel(x, y));
                (0..3).any(|k| a[k].abs_diff(c[k]) > 24)
            })
            .count();
        assert!(
            differ * 100 < region.len(),
            "WebGPU and WebGL2 draw different 3-D views: {differ} of {} pixels differ",
            region.len()
        );
        eprintln!(
            "browser: WebGPU against WebGL2, 3-D view: {differ} of {} pixels differ",
            region.len()
        );
    }
    b.document()
}
