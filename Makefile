# hillsim: build, serve and test. `make run` and `make test` work on a fresh machine
# (they install what is missing: the wasm32 target, pinned wasm-bindgen-cli and wasm-pack, npm packages).

SHELL := /bin/bash
export PATH := $(HOME)/.cargo/bin:$(CURDIR)/node_modules/.bin:$(PATH)

WASM_BINDGEN_VERSION := 0.2.130
WASM_PACK_VERSION := 0.15.1
PORT ?= 8000
CHROMEDRIVER ?= /usr/bin/chromedriver
WASM_PACK := wasm-pack
PKG := www/pkg/hillsim_bg.wasm

.PHONY: run serve build tools test test-rust test-core test-wasm-node test-wasm-chrome test-artifact test-e2e bench dist clean

run: tools build
	@echo "hillsim is served at http://127.0.0.1:$(PORT)/index.html  (Ctrl-C to stop)"
	python3 -m http.server $(PORT) --bind 127.0.0.1

serve:
	@echo "http://127.0.0.1:$(PORT)/index.html"
	python3 -m http.server $(PORT) --bind 127.0.0.1

# ---- toolchain ---------------------------------------------------------------------------
tools: .tools-stamp node_modules/.package-lock.json

.tools-stamp:
	rustup target list --installed | grep -q wasm32-unknown-unknown || rustup target add wasm32-unknown-unknown
	wasm-bindgen --version 2>/dev/null | grep -q "$(WASM_BINDGEN_VERSION)" || cargo install wasm-bindgen-cli --version $(WASM_BINDGEN_VERSION)
	wasm-pack --version 2>/dev/null | grep -q "$(WASM_PACK_VERSION)" || cargo install wasm-pack --version $(WASM_PACK_VERSION) --locked
	touch $@

node_modules/.package-lock.json: package.json package-lock.json
	npm ci --no-audit --no-fund

# ---- build -------------------------------------------------------------------------------
build: tools $(PKG) www/vendor/uPlot.esm.js

$(PKG): Cargo.toml Cargo.lock $(shell find src -name '*.rs')
	$(WASM_PACK) build --target web --release --mode no-install --out-dir www/pkg --no-pack
	rm -f www/pkg/.gitignore

www/vendor/uPlot.esm.js: node_modules/.package-lock.json
	mkdir -p www/vendor
	cp node_modules/uplot/dist/uPlot.esm.js node_modules/uplot/dist/uPlot.min.css www/vendor/

dist: build
	node tools/build-dist.mjs

# ---- tests -------------------------------------------------------------------------------
test: tools test-rust test-core test-wasm-node test-wasm-chrome test-artifact test-e2e

# (the benches are compiled too, so that `make bench` cannot rot unseen)
test-rust:
	cargo test --release
	cargo bench --no-run

test-core:
	cargo test --release --no-default-features

test-wasm-node: tools
	$(WASM_PACK) test --node --release --mode no-install

# the log must say it ran in Chrome and count the tests; "skipping" is a failure
test-wasm-chrome: tools
	mkdir -p target
	set -o pipefail; WASM_BINDGEN_USE_BROWSER=1 $(WASM_PACK) test --headless --chrome --chromedriver $(CHROMEDRIVER) --release --mode no-install 2>&1 | tee target/wasm-chrome.log
	grep -q "Running headless tests in Chrome" target/wasm-chrome.log
	grep -Eq "test result: ok\. [1-9][0-9]* passed" target/wasm-chrome.log
	! grep -qi "skipping" target/wasm-chrome.log

# size budget and a smoke run of the release artifact (not timings)
test-artifact: dist
	node tools/check-artifact.mjs

test-e2e: build
	node tests/e2e/run.mjs

bench: build
	bash tools/bench.sh

clean:
	cargo clean
	rm -rf www/pkg www/vendor dist .tools-stamp
