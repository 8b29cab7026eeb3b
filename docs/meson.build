# The API reference (HTML) from the Doxygen comments of the public headers:
# meson setup -Ddocs=enabled, then meson compile -C build docs; it lands in
# build/docs/api/html and is installed under share/doc/dieselsim.
doxygen = find_program('doxygen', required: docs_opt)
dot = find_program('dot', required: false)
doxyfile_conf = configuration_data({
  'VERSION': meson.project_version(),
  'SRCDIR': meson.project_source_root(),
  'OUTPUT': meson.current_build_dir() / 'api',
  'WARN_LOGFILE': meson.current_build_dir() / 'doxygen-warnings.log',
  'HAVE_DOT': dot.found() ? 'YES' : 'NO',
})
doxyfile = configure_file(input: 'Doxyfile.in', output: 'Doxyfile', configuration: doxyfile_conf)
if doxygen.found() and docs_opt.allowed()
  custom_target('docs', input: doxyfile, output: 'api', command: [doxygen, '@INPUT@'],
                depend_files: files('Doxyfile.in'), build_by_default: docs_opt.enabled(),
                install: docs_opt.enabled(),
                install_dir: get_option('datadir') / 'doc' / 'dieselsim')
endif
