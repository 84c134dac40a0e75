# The browser display (issue 17, docs/ui_protocol.md): src/*.js bundled with esbuild (from npm,
# web/node_modules made by `npm ci` in scripts/install-deps) into <build>/share/teleprog/web with
# index.html and style.css, the folder the station serves (<bin>/../share/teleprog/web). Nothing is
# fetched at run time.
set(TP_WEB_OUT ${PROJECT_BINARY_DIR}/share/teleprog/web)
set(TP_ESBUILD ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/.bin/esbuild)
file(GLOB TP_WEB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.js)
find_program(TP_NODE node)
# Globbed so that a later `npm ci` makes the next build configure again and bundle the display.
file(GLOB TP_ESBUILD_FOUND CONFIGURE_DEPENDS ${TP_ESBUILD})
if(TP_NODE AND TP_ESBUILD_FOUND)
  add_custom_command(
    OUTPUT ${TP_WEB_OUT}/app.js ${TP_WEB_OUT}/index.html ${TP_WEB_OUT}/style.css
    COMMAND ${TP_ESBUILD} ${CMAKE_CURRENT_SOURCE_DIR}/src/main.js --bundle --format=esm --target=es2020 --minify
            --sourcemap --log-level=warning --outfile=${TP_WEB_OUT}/app.js
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/index.html ${CMAKE_CURRENT_SOURCE_DIR}/style.css ${TP_WEB_OUT}/
    DEPENDS ${TP_WEB_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/index.html ${CMAKE_CURRENT_SOURCE_DIR}/style.css
            ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
    COMMENT "Bundling the browser display (esbuild) into ${TP_WEB_OUT}"
    VERBATIM)
  add_custom_target(tp_web ALL DEPENDS ${TP_WEB_OUT}/app.js ${TP_WEB_OUT}/index.html ${TP_WEB_OUT}/style.css)
  set(TELEPROG_HAVE_WEB ON PARENT_SCOPE)
else()
  message(WARNING "web/node_modules/.bin/esbuild or node not found: the browser display is not built and its tests "
                  "are skipped (scripts/install-deps installs Node.js and runs `npm ci` in web/)")
  set(TELEPROG_HAVE_WEB OFF PARENT_SCOPE)
endif()
