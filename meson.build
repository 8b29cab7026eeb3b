project(
  'dieselsim',
  'c',
  version: '0.2.0',
  license: 'MIT',
  meson_version: '>= 1.0.0',
  default_options: [
    'c_std=c11',
    'warning_level=3',
    'buildtype=debugoptimized',
    'b_ndebug=if-release',
  ],
)

cc = meson.get_compiler('c')
add_project_arguments(
  '-D_DEFAULT_SOURCE',
  cc.get_supported_arguments('-Wshadow', '-Wstrict-prototypes', '-Wmissing-prototypes',
                             '-Wno-missing-field-initializers'),
  language: 'c',
)

m_dep = cc.find_library('m', required: false)
thread_dep = dependency('threads')

# GSL stays private.  Bundled (default): the static libgsl.a is linked into
# libdieselsim and hidden by the version script, so the library can switch
# off the error handler of its own copy without touching the host's.
if get_option('bundle_gsl')
  gsl_dep = declare_dependency(
    dependencies: [
      cc.find_library('gsl', static: true),
      cc.find_library('gslcblas'),
      dependency('gsl').partial_dependency(compile_args: true),
    ],
    compile_args: ['-DDS_BUNDLED_GSL'],
  )
else
  gsl_dep = dependency('gsl')
endif

inc = include_directories('include')

subdir('lib')

dieselsim_dep = declare_dependency(link_with: libdieselsim, include_directories: inc)
meson.override_dependency('dieselsim', dieselsim_dep)

install_subdir('include/dieselsim', install_dir: get_option('includedir'))

# dieselsim.pc: a program linking the shared library needs nothing else.
# For `pkg-config --static`: bundled GSL lives inside libdieselsim.so, only
# the shared libgslcblas stays outside; otherwise GSL comes from gsl.pc.
# The private lists are written out because pkg.generate() would copy the
# static libgsl.a path of the bundled build into Libs.private.
# (A static libdieselsim.a does not contain GSL: it needs -lgsl too.)
gsl_libs_private = []
if get_option('bundle_gsl')
  gsl_libs_private = get_option('default_library') == 'shared' ? ['-lgslcblas'] : ['-lgsl', '-lgslcblas']
endif
pkg = import('pkgconfig')
pkg.generate(
  name: 'dieselsim',
  description: 'Transient multi-cylinder turbocharged DI diesel engine simulation',
  version: meson.project_version(),
  filebase: 'dieselsim',
  libraries: ['-L${libdir}', '-ldieselsim'],
  requires_private: get_option('bundle_gsl') ? [] : ['gsl'],
  libraries_private: gsl_libs_private + ['-lm', '-pthread'],
)

if get_option('examples')
  subdir('examples')
endif

subdir('bindings/python')

subdir('docs')

if get_option('tests').allowed()
  subdir('tests')
endif
