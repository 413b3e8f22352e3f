/*
 * asmesh — adaptive meshes on evolving closed surfaces (C API).
 *
 * After V. Cristini, J. Blawzdziewicz & M. Loewenberg, "An adaptive mesh
 * algorithm for evolving surfaces: simulations of drop breakup and
 * coalescence", J. Comput. Phys. 168 (2001) 445-463.
 *
 * This header is the manual. Conventions that hold for every function:
 *
 *  - Handles are opaque (asm_mesh, asm_params, asm_series). Each has a
 *    create and a destroy function; destroy(NULL) is a no-op.
 *  - Every fallible function returns an asm_status: ASM_OK (0) or a negative
 *    ASM_E_* code. On failure asm_last_error() holds a message naming what
 *    was wrong and where (argument, vertex, triangle, file and line).
 *  - A failed call leaves its handle and the caller's arrays as they were.
 *  - Outputs come first in the argument list; a single output is named out.
 *    Arrays are copied out into caller buffers: query the count, allocate,
 *    fill. Memory the library returns is freed with asm_free().
 *  - Sizes are size_t, vertex indices int32_t (0-based), coordinates double
 *    interleaved x,y,z; flags and enumerations are passed as int32_t.
 *  - Nothing is printed; no C++ exception, abort or exit leaves the library.
 *    Diagnostics go to the optional log callback (asm_set_log_callback).
 *  - Thread safety: distinct handles may be used from distinct threads at
 *    once; one handle must not be used by two threads at a time without the
 *    host's own lock. OpenMP threads inside a call follow the host's
 *    OMP_NUM_THREADS / omp_set_num_threads (a parameter can cap them).
 *    Callbacks are always called on the thread that called the library.
 *  - Units (as in the paper): lengths in drop radius a, time in mu a/sigma,
 *    velocities in sigma/mu.
 *
 * Plain C99; compiles as C++ too.
 */
#ifndef ASMESH_ASMESH_H
#define ASMESH_ASMESH_H

#include <stddef.h>
#include <stdint.h>

#include "asmesh/asmesh_version.h"

#if defined(ASMESH_BUILDING_LIBRARY)
#define ASM_API __attribute__((visibility("default")))
#else
#define ASM_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------ */
/* Status codes                                                              */
/* ------------------------------------------------------------------------ */

/** Result of every fallible call: ASM_OK or one of the ASM_E_* codes. */
typedef int32_t asm_status;

#define ASM_OK 0
#define ASM_E_INVALID_ARGUMENT (-1) /**< NULL pointer, bad size or value   */
#define ASM_E_INVALID_MESH (-2)     /**< mesh violates the input rules     */
#define ASM_E_IO (-3)               /**< file cannot be opened/read/written */
#define ASM_E_FORMAT (-4)           /**< malformed file or buffer contents */
#define ASM_E_OUT_OF_MEMORY (-5)    /**< allocation failed                  */
#define ASM_E_CALLBACK (-6)         /**< a host callback returned non-zero */
#define ASM_E_NOT_CONVERGED (-7)    /**< iteration cap reached; mesh valid  */
#define ASM_E_UNSUPPORTED (-8)      /**< feature or format not available    */
#define ASM_E_INTERNAL (-9)         /**< a bug in asmesh: please report it  */
#define ASM_E_LIMIT (-10)           /**< a size cap from the params is hit  */
#define ASM_E_NOT_FOUND (-11)       /**< no field/metadata of that name     */

/** Static name of a status code ("ASM_OK", "ASM_E_FORMAT", ...); never NULL. */
ASM_API const char *asm_status_string(asm_status status);

/**
 * Message describing the last failure on the calling thread (thread-local),
 * e.g. "asm_mesh_create: triangle 17 uses vertex 40, but there are only 12
 * vertices". Never NULL; "" if nothing failed yet on this thread. The text
 * stays valid until the next failing asmesh call on the same thread.
 */
ASM_API const char *asm_last_error(void);

/* ------------------------------------------------------------------------ */
/* Version                                                                   */
/* ------------------------------------------------------------------------ */

/** Run-time version as MAJOR*10000 + MINOR*100 + PATCH (cf. ASM_VERSION). */
ASM_API uint32_t asm_version(void);

/** Run-time version string "MAJOR.MINOR.PATCH". */
ASM_API const char *asm_version_string(void);

/* ------------------------------------------------------------------------ */
/* Memory and logging                                                        */
/* ------------------------------------------------------------------------ */

/** Frees memory returned by the library (e.g. by asm_mesh_encode). NULL ok. */
ASM_API void asm_free(void *ptr);

#define ASM_LOG_ERROR 0
#define ASM_LOG_WARNING 1
#define ASM_LOG_INFO 2
#define ASM_LOG_DEBUG 3

/**
 * Log callback: level is one of ASM_LOG_*; message is valid only during the
 * call. Called on the thread that called the library.
 */
typedef void (*asm_log_fn)(int32_t level, const char *message, void *user_data);

/**
 * Installs a process-wide log callback (NULL removes it) receiving messages
 * up to max_level. The library never prints; without a callback diagnostics
 * are dropped. Safe to call from any thread.
 */
ASM_API void asm_set_log_callback(asm_log_fn fn, int32_t max_level,
                                  void *user_data);

/* ------------------------------------------------------------------------ */
/* Parameters                                                                */
/* ------------------------------------------------------------------------ */

/** Opaque set of parameters; a NULL asm_params pointer means the defaults. */
typedef struct asm_params asm_params;

/*
 * Parameter keys. Each key holds a double or an integer (see asm_param_type);
 * defaults are the paper's. New keys are only ever appended.
 */
#define ASM_PARAM_ALPHA 1            /**< double, resolution alpha (eq. 3); 0.2 */
#define ASM_PARAM_MAX_LENGTH 2       /**< double, L0 (eq. 5); 0 = volume-equivalent radius */
#define ASM_PARAM_EPSILON 3          /**< double, equilibration epsilon (eq. 11); 0.05 */
#define ASM_PARAM_RELAX_STEP 4       /**< double, relaxation step (A.1.1); 0.25 */
#define ASM_PARAM_GAP_COEFFICIENT 5  /**< double, c2 (eq. 7); 0 = no gap scale */
#define ASM_PARAM_MAX_PASSES 6       /**< int, restructuring pass cap; 100 */
#define ASM_PARAM_MAX_THREADS 7      /**< int, OpenMP thread cap; 0 = host's */
#define ASM_PARAM_MAX_VERTICES 8     /**< int, node cap for any mesh; 2e7 */
#define ASM_PARAM_DRACO_BITS 9       /**< int, Draco quantization 8..24; 0 = exact */
#define ASM_PARAM_DRACO_SPEED 10     /**< int, Draco speed 0 (best) .. 10; 5 */
#define ASM_PARAM_PLY_ASCII 11       /**< int, 1 = write ASCII PLY; 0 */
#define ASM_PARAM_TIME_STEP_FACTOR 12 /**< double, C in dt = C l_min (asm_step, dt = 0) */
#define ASM_PARAM_BEM_TOLERANCE 13   /**< double, relative residual of the drop solver */
#define ASM_PARAM_BEM_MAX_ITERATIONS 14 /**< int, cap on the drop solver's iterations */
#define ASM_PARAM_NORMAL_VELOCITY 15 /**< int, 1 = move nodes with n (n . u) only; 0 = with u */
#define ASM_PARAM_FEATURES 16        /**< int, 1 = keep sharp edges, corners and cone points; 0 */
#define ASM_PARAM_VALENCE_BAND 17    /**< double, reconnection's offset towards Nc 6; 0.25 (0 = A.1 alone) */
#define ASM_PARAM_COUNT_ 18          /**< one past the last key (internal) */

#define ASM_PARAM_TYPE_DOUBLE 1
#define ASM_PARAM_TYPE_INT 2

/** Creates a params object holding the defaults. */
ASM_API asm_status asm_params_create(asm_params **out);

/** Copies a params object. */
ASM_API asm_status asm_params_clone(asm_params **out, const asm_params *params);

/** Frees a params object; NULL is a no-op. */
ASM_API void asm_params_destroy(asm_params *params);

/**
 * Sets a double-valued key. Fails with ASM_E_INVALID_ARGUMENT (message naming
 * the parameter and its bounds) for an unknown key, an integer key, NaN or a
 * value outside the bounds; the object is then unchanged.
 */
ASM_API asm_status asm_params_set_double(asm_params *params, int32_t key,
                                         double value);

/** Sets an integer-valued key; same rules as asm_params_set_double. */
ASM_API asm_status asm_params_set_int(asm_params *params, int32_t key,
                                      int64_t value);

/** Reads a double key; params may be NULL (defaults). */
ASM_API asm_status asm_params_get_double(double *out, const asm_params *params,
                                         int32_t key);

/** Reads an integer key; params may be NULL (defaults). */
ASM_API asm_status asm_params_get_int(int64_t *out, const asm_params *params,
                                      int32_t key);

/** Inclusive bounds of a key (integer keys report them as doubles). */
ASM_API asm_status asm_params_bounds(double *out_min, double *out_max,
                                     int32_t key);

/** Type of a key: ASM_PARAM_TYPE_DOUBLE or ASM_PARAM_TYPE_INT. */
ASM_API asm_status asm_param_type(int32_t *out, int32_t key);

/** Static lower-case name of a key ("alpha", ...), or NULL if unknown. */
ASM_API const char *asm_param_name(int32_t key);

/* ------------------------------------------------------------------------ */
/* Meshes                                                                    */
/* ------------------------------------------------------------------------ */

/**
 * Opaque mesh: one or more closed, oriented (outward normals), manifold
 * triangulated surfaces ("drops"), their named vertex fields and metadata.
 * Surfaces are numbered 0..n-1 by their lowest vertex index.
 */
typedef struct asm_mesh asm_mesh;

/**
 * Creates a mesh from n_vertices interleaved xyz coordinates and n_triangles
 * vertex-index triples (counter-clockwise seen from outside). Checks: non-NULL
 * arrays, counts >= 4 vertices and 4 triangles and within the node cap,
 * indices in range, finite coordinates, no triangle with a repeated vertex or
 * zero area, no duplicate triangle, every edge shared by exactly two
 * triangles with opposite orientation, every vertex star a single fan, and a
 * positive enclosed volume for every surface. The first violation fails with
 * ASM_E_INVALID_MESH and a message naming the element (NULL arrays give
 * ASM_E_INVALID_ARGUMENT, counts over the node cap ASM_E_LIMIT). Arrays are
 * copied.
 */
ASM_API asm_status asm_mesh_create(asm_mesh **out, const double *xyz,
                                   size_t n_vertices, const int32_t *triangles,
                                   size_t n_triangles);

/**
 * Icosahedral sphere: the icosahedron subdivided `subdivisions` times (each
 * triangle into four) and projected onto the sphere: 12, 42, 162, 642, 2562,
 * 10242, ... vertices (10*4^k + 2). center may be NULL (origin).
 */
ASM_API asm_status asm_mesh_create_sphere(asm_mesh **out, int32_t subdivisions,
                                          double radius, const double *center);

/** Ellipsoid with semi-axes a, b, c along x, y, z: the icosahedral sphere
 *  mesh scaled. center may be NULL. */
ASM_API asm_status asm_mesh_create_ellipsoid(asm_mesh **out,
                                             int32_t subdivisions, double a,
                                             double b, double c,
                                             const double *center);

/**
 * Radius callback of a star-shaped surface: for n unit directions dirs
 * (interleaved xyz) writes n radii into out_r. Returns 0 on success; any other
 * value aborts the call with ASM_E_CALLBACK.
 */
typedef int (*asm_radius_fn)(double *out_r, const double *dirs, size_t n,
                             void *user_data);

/**
 * Star-shaped surface x = c + r(d) d: the icosahedral sphere of the given
 * subdivision level with each node moved to radius r along its direction d
 * (the paper's construction of initial meshes, Sec. 3). The callback is
 * called once with all directions. Radii must be finite and positive.
 */
ASM_API asm_status asm_mesh_create_star(asm_mesh **out, int32_t subdivisions,
                                        asm_radius_fn radius,
                                        const double *center, void *user_data);

/** Frees a mesh; NULL is a no-op. */
ASM_API void asm_mesh_destroy(asm_mesh *mesh);

/** Deep copy, with fields and metadata. */
ASM_API asm_status asm_mesh_clone(asm_mesh **out, const asm_mesh *mesh);

/** Merges the surfaces of b into a copy of a (several drops in one mesh).
 *  Fields present in both with the same components are kept (with a's
 *  flags), others dropped (each logged at ASM_LOG_WARNING); on a metadata key
 *  present in both, a's value wins. The result holds both meshes'
 *  length-scale callbacks, a's first (ASM_E_LIMIT if together more than
 *  ASM_MAX_LENGTH_SCALES), and a's time. */
ASM_API asm_status asm_mesh_merge(asm_mesh **out, const asm_mesh *a,
                                  const asm_mesh *b);

/** Number of vertices. */
ASM_API asm_status asm_mesh_vertex_count(size_t *out, const asm_mesh *mesh);
/** Number of triangles. */
ASM_API asm_status asm_mesh_triangle_count(size_t *out, const asm_mesh *mesh);
/** Number of closed surfaces (connected components). */
ASM_API asm_status asm_mesh_surface_count(size_t *out, const asm_mesh *mesh);

/** Copies the vertices (3 doubles each) into out; capacity counts vertices
 *  and must be at least asm_mesh_vertex_count. */
ASM_API asm_status asm_mesh_get_vertices(double *out, size_t capacity,
                                         const asm_mesh *mesh);

/** Copies the triangles (3 int32 each); capacity counts triangles. */
ASM_API asm_status asm_mesh_get_triangles(int32_t *out, size_t capacity,
                                          const asm_mesh *mesh);

/** Copies the surface index of each vertex; capacity counts vertices.
 *  Surfaces (connected components) are numbered 0, 1, ... by their lowest
 *  vertex index when a mesh is created, read or merged; asm_restructure
 *  and asm_step keep every surface's number. */
ASM_API asm_status asm_mesh_get_surface_ids(int32_t *out, size_t capacity,
                                            const asm_mesh *mesh);

/**
 * Replaces all vertex positions (connectivity unchanged), e.g. after the
 * host moved the nodes. n_vertices must equal the vertex count. Coordinates
 * must be finite; no triangle may become degenerate and every surface must
 * keep a positive volume. On failure the mesh is unchanged.
 */
ASM_API asm_status asm_mesh_set_vertices(asm_mesh *mesh, const double *xyz,
                                         size_t n_vertices);

/** Selects every surface in the measures below. */
#define ASM_ALL_SURFACES (-1)

/** Area of one surface (index) or of all (ASM_ALL_SURFACES). */
ASM_API asm_status asm_mesh_area(double *out, const asm_mesh *mesh,
                                 int32_t surface);
/** Enclosed volume of one surface or the sum over all. */
ASM_API asm_status asm_mesh_volume(double *out, const asm_mesh *mesh,
                                   int32_t surface);
/** Centroid (of the enclosed volume) into out[3]. */
ASM_API asm_status asm_mesh_centroid(double *out, const asm_mesh *mesh,
                                     int32_t surface);

/* ------------------------------------------------------------------------ */
/* Vertex fields                                                             */
/* ------------------------------------------------------------------------ */

/** Field flag: the field is a density whose surface integral the remesher
 *  conserves (e.g. surfactant concentration). */
#define ASM_FIELD_CONSERVED 1

/**
 * Adds a zero-initialised per-vertex field of 1..16 components. Names are
 * 1..63 characters of [A-Za-z0-9_.-] and unique; names starting with "asm_"
 * are reserved. Fields follow the vertices through every operation.
 */
ASM_API asm_status asm_mesh_field_add(asm_mesh *mesh, const char *name,
                                      int32_t components, int32_t flags);

/** Removes a field; ASM_E_NOT_FOUND if there is none of that name. */
ASM_API asm_status asm_mesh_field_remove(asm_mesh *mesh, const char *name);

/** Number of fields. */
ASM_API asm_status asm_mesh_field_count(size_t *out, const asm_mesh *mesh);

/** Name of field `index` (0-based); the string belongs to the mesh and is
 *  valid until the mesh's fields change or the mesh is destroyed. */
ASM_API asm_status asm_mesh_field_name(const char **out, const asm_mesh *mesh,
                                       size_t index);

/** Number of components of a field. */
ASM_API asm_status asm_mesh_field_components(int32_t *out,
                                             const asm_mesh *mesh,
                                             const char *name);

/** Flags of a field (ASM_FIELD_*). */
ASM_API asm_status asm_mesh_field_flags(int32_t *out, const asm_mesh *mesh,
                                        const char *name);

/** Copies a field's values (vertex-major: components of vertex 0 first);
 *  capacity counts doubles and must be >= vertices * components. */
ASM_API asm_status asm_mesh_field_get(double *out, size_t capacity,
                                      const asm_mesh *mesh, const char *name);

/** Sets a field's values; n_values must equal vertices * components and all
 *  values must be finite. */
ASM_API asm_status asm_mesh_field_set(asm_mesh *mesh, const char *name,
                                      const double *values, size_t n_values);

/* ------------------------------------------------------------------------ */
/* Metadata (string key/value pairs stored with the mesh, e.g. "time")      */
/* ------------------------------------------------------------------------ */

/** Sets (or, with value NULL, removes) a metadata entry. Keys as field
 *  names; values are UTF-8 strings of at most 65535 bytes. */
ASM_API asm_status asm_mesh_set_metadata(asm_mesh *mesh, const char *key,
                                         const char *value);

/** Looks a metadata value up; the string belongs to the mesh. */
ASM_API asm_status asm_mesh_get_metadata(const char **out, const asm_mesh *mesh,
                                         const char *key);

/** Number of metadata entries. */
ASM_API asm_status asm_mesh_metadata_count(size_t *out, const asm_mesh *mesh);

/** Key of metadata entry `index` (entries are sorted by key). */
ASM_API asm_status asm_mesh_metadata_key(const char **out, const asm_mesh *mesh,
                                         size_t index);

/* ------------------------------------------------------------------------ */
/* Mesh I/O                                                                  */
/* ------------------------------------------------------------------------ */

#define ASM_FORMAT_AUTO 0 /**< from the file name's extension */
#define ASM_FORMAT_OBJ 1  /**< Wavefront .obj (v/f records)   */
#define ASM_FORMAT_OFF 2  /**< .off                           */
#define ASM_FORMAT_PLY 3  /**< .ply ASCII or binary LE/BE (read), see ASM_PARAM_PLY_ASCII (write) */
#define ASM_FORMAT_VTP 4  /**< VTK XML PolyData .vtp (write only) */
#define ASM_FORMAT_DRACO 5 /**< Google Draco .drc             */

/**
 * Reads a mesh file and validates it as asm_mesh_create does. Format errors
 * name the file and line (or byte offset); header counts beyond the node cap
 * (ASM_PARAM_MAX_VERTICES) or beyond what the file's size can hold are
 * refused before anything is allocated. PLY vertex properties other than
 * x,y,z and Draco generic attributes become fields. params may be NULL.
 */
ASM_API asm_status asm_mesh_read(asm_mesh **out, const char *path,
                                 int32_t format, const asm_params *params);

/**
 * Writes a mesh. OBJ/OFF hold geometry only; PLY and VTP also hold every
 * field (VTP as point data, with the surface ids); Draco holds every field
 * and the metadata. Draco: ASM_PARAM_DRACO_BITS = 0 writes exactly (bit for
 * bit, vertex and triangle order kept); 8..24 quantizes positions to that
 * many bits and compresses with edgebreaker (vertex order is restored on
 * reading; triangle order is not kept).
 */
ASM_API asm_status asm_mesh_write(const asm_mesh *mesh, const char *path,
                                  int32_t format, const asm_params *params);

/**
 * Encodes a mesh as Draco into a new buffer (free it with asm_free), with the
 * same rules as asm_mesh_write for ASM_FORMAT_DRACO.
 */
ASM_API asm_status asm_mesh_encode(void **out, size_t *out_size,
                                   const asm_mesh *mesh,
                                   const asm_params *params);

/** Decodes a Draco buffer produced by asm_mesh_encode or any Draco encoder. */
ASM_API asm_status asm_mesh_decode(asm_mesh **out, const void *data,
                                   size_t size, const asm_params *params);

/** Time series of VTK XML files: one .vtp per frame and a .pvd index. */
typedef struct asm_series asm_series;

/**
 * Starts a series: frames are written as DIR/PREFIX_000000.vtp, ... and the
 * collection as DIR/PREFIX.pvd, rewritten after every frame so that it is
 * always complete. The directory must exist.
 */
ASM_API asm_status asm_series_create(asm_series **out, const char *directory,
                                     const char *prefix);

/** Writes one frame at the given time (times must not decrease). */
ASM_API asm_status asm_series_write(asm_series *series, const asm_mesh *mesh,
                                    double time);

/** Frees a series handle (the files stay); NULL is a no-op. */
ASM_API void asm_series_destroy(asm_series *series);

/* ------------------------------------------------------------------------ */
/* Adaptive restructuring (Sec. 2 and Appendix A of the paper)               */
/* ------------------------------------------------------------------------ */

/**
 * User length-scale callback: one of the L_k of eq. (5), L = min(L0, L1, L2,
 * user ...). Called with the mesh's n current vertices: positions xyz
 * (3 n), unit outward normals (3 n) and principal curvatures (2 n: kmin, kmax
 * per vertex) from the library's local surface fits (docs/geometry.md; the
 * values asm_mesh_geometry gives for ASM_GEOMETRY_NORMALS / _CURVATURES; at
 * a vertex whose fit fails,
 * the area-weighted normal and curvatures 0); `mesh` may be read with the
 * const asm_mesh_* functions (e.g. asm_mesh_field_get for a membrane-strain
 * or surfactant field), never modified. Writes n lengths into out_length,
 * which arrives filled with +INFINITY (= no bound at that vertex). Each must
 * be > 0 and not NaN. Returns 0 on success; any other value aborts the
 * calling function with ASM_E_CALLBACK, the mesh unchanged. With several
 * callbacks L is the minimum over all of them; they are called in the order
 * they were added, and the first failure stops the call.
 *
 * Called once per asm_restructure (and per asm_mesh_quality and
 * asm_mesh_geometry of LENGTH_SCALE, DENSITY or EDGE_LENGTH), before any
 * node moves, always on the thread that called the library -- never from an
 * OpenMP worker thread. The lengths are taken at the input's nodes and
 * interpolated over the surface during the restructuring.
 */
typedef int (*asm_length_scale_fn)(double *out_length, const asm_mesh *mesh,
                                   const double *xyz, const double *normals,
                                   const double *curvatures, size_t n,
                                   void *user_data);

/** Most length-scale callbacks one mesh holds. */
#define ASM_MAX_LENGTH_SCALES 8

/**
 * Registers a length-scale callback on the mesh (at most
 * ASM_MAX_LENGTH_SCALES; ASM_E_LIMIT beyond). The registration is copied by
 * asm_mesh_clone and kept through asm_restructure and asm_step; user_data
 * must outlive it.
 */
ASM_API asm_status asm_mesh_add_length_scale(asm_mesh *mesh,
                                             asm_length_scale_fn fn,
                                             void *user_data);

/** Removes every length-scale callback of the mesh. */
ASM_API asm_status asm_mesh_clear_length_scales(asm_mesh *mesh);

/**
 * Report of asm_restructure. Set struct_size = sizeof(asm_restructure_report)
 * before the call; the library fills at most struct_size bytes (and leaves
 * struct_size itself as it was), so a host compiled against an older,
 * shorter struct keeps working. struct_size below sizeof(size_t) or above
 * 65536 is refused with ASM_E_INVALID_ARGUMENT before anything changes.
 * nodes_out = nodes_in + nodes_added - nodes_removed.
 */
typedef struct asm_restructure_report {
  size_t struct_size;
  int64_t nodes_in;         /**< vertices before */
  int64_t nodes_out;        /**< vertices after */
  int64_t nodes_added;      /**< by three-node additions (Fig. 10) and repair */
  int64_t nodes_removed;    /**< by one-node subtractions (Fig. 11) and repair */
  int64_t flips;            /**< reconnections (A.1), valence clean-up and repair flips */
  int64_t relax_iterations; /**< relaxation steps of eq. (9), global + local */
  int32_t passes;           /**< restructuring passes (both phases, docs/remesher.md) */
  int32_t converged;        /**< 1 if (11), (12) and (A.1) hold everywhere */
  double energy_before;     /**< mesh energy eq. (1) of the input */
  double energy_after;      /**< mesh energy eq. (1) of the output */
  double max_tension;       /**< max over edges of |l / l0 - 1| at the end */
  double max_speed;         /**< max relaxation speed |xdot| of eq. (11) at the end */
  double target_nodes;      /**< integral of rho0 over the output (eq. 14; rho0 of the input's surface) */
  double seconds;           /**< wall-clock time of the call */
  int64_t kept_nodes;       /**< nodes kept as sharp features (ASM_PARAM_FEATURES), last round */
} asm_restructure_report;

/**
 * Restructures the mesh in place (Sec. 2.2, App. A): length scales from
 * curvature (eq. 6), gaps to other surfaces (eq. 7-8, ASM_PARAM_GAP_COEFFICIENT)
 * and the registered callbacks; spring relaxation, three-node addition,
 * one-node subtraction and reconnection until eq. (11), (12) and (A.1) hold.
 * Nodes stay on the smooth surface of the input (local parabolic fits).
 * Input with nodes of Nc < 5 or poor angles is repaired first. Fields are
 * interpolated at new nodes; ASM_FIELD_CONSERVED fields keep their surface
 * integral. Parameters: ALPHA, MAX_LENGTH, EPSILON, RELAX_STEP,
 * GAP_COEFFICIENT, MAX_PASSES, MAX_THREADS, MAX_VERTICES, FEATURES,
 * VALENCE_BAND (where a flip moves the valences of its four nodes towards 6,
 * criterion A.1 with that offset in its margin; 0 = the paper's A.1). With
 * ASM_PARAM_FEATURES = 1 (experimental) the nodes the fits do not resolve
 * (sharp edges, corners, cone points) and their neighbours stay where they
 * are, and edges between them stay on the input's polyhedron: a CAD part
 * keeps its edges and corners. Without it such input is refused (the
 * message says so). report may be NULL;
 * it is written on success and on ASM_E_NOT_CONVERGED only. The velocities
 * asm_step keeps for its next warm start are interpolated to the new nodes.
 * The call repeats itself on its own output while a round adds and removes
 * more than 1 % of the nodes or reaches its pass cap (at most 3 rounds; the
 * report sums them, and MAX_PASSES caps each), so that restructuring the
 * result again changes under 1 % of it; callbacks are called once, later
 * rounds interpolate their lengths.
 *
 * Errors (mesh unchanged): ASM_E_INVALID_ARGUMENT, ASM_E_CALLBACK (a callback
 * failed or returned a length <= 0 or NaN; the message names the vertex),
 * ASM_E_INVALID_MESH (input the fits cannot accept, with the reason; or a
 * result that failed the final check -- non-finite, degenerate or folded
 * triangles, a surface's volume off by more than a factor 4 -- because the
 * input does not resolve its own surface: "restructuring this mesh failed"),
 * ASM_E_LIMIT (the target node count exceeds ASM_PARAM_MAX_VERTICES; checked
 * before refining). ASM_E_NOT_CONVERGED: the last round reached the pass cap;
 * the mesh IS restructured (valid, not fully equilibrated) and the report
 * filled.
 */
ASM_API asm_status asm_restructure(asm_mesh *mesh, const asm_params *params,
                                   asm_restructure_report *report);

/* Per-vertex quantities of asm_mesh_geometry (components in brackets). */
#define ASM_GEOMETRY_NORMALS 1        /**< [3] unit outward normal */
#define ASM_GEOMETRY_CURVATURES 2     /**< [2] kmin, kmax (1/R, 1/R on a sphere) */
#define ASM_GEOMETRY_MEAN_CURVATURE 3 /**< [1] (kmin + kmax) / 2 */
#define ASM_GEOMETRY_LENGTH_SCALE 4   /**< [1] L of eq. (5), with gap and callbacks */
#define ASM_GEOMETRY_DENSITY 5        /**< [1] optimal node density rho0, eq. (14) */
#define ASM_GEOMETRY_EDGE_LENGTH 6    /**< [1] optimal edge length l0' at the node, eq. (A.4) */
#define ASM_GEOMETRY_GAP 7            /**< [1] distance h to the nearest other surface; +inf if none */

/** Number of doubles per vertex of a geometry quantity. */
ASM_API asm_status asm_geometry_components(int32_t *out, int32_t quantity);

/**
 * Computes a per-vertex quantity (ASM_GEOMETRY_*) from the local parabolic
 * fits into out (vertex-major); capacity counts doubles and must be at least
 * vertices * components. NORMALS, CURVATURES and MEAN_CURVATURE are what the
 * length-scale callbacks see (at a vertex whose fit fails: the area-weighted
 * normal and curvature 0). LENGTH_SCALE, DENSITY and EDGE_LENGTH are what
 * asm_restructure would use on this mesh: they take ALPHA, MAX_LENGTH and
 * GAP_COEFFICIENT from the params, call the mesh's length-scale callbacks,
 * and fail with ASM_E_INVALID_MESH (naming the vertex) where a fit fails.
 * GAP does not depend on GAP_COEFFICIENT and calls no callback. On failure
 * out is untouched.
 */
ASM_API asm_status asm_mesh_geometry(double *out, size_t capacity,
                                     const asm_mesh *mesh,
                                     const asm_params *params,
                                     int32_t quantity);

/** Bins of asm_quality.valence: valence[k] counts nodes of Nc = k; the last
 *  bin counts Nc >= ASM_VALENCE_BINS - 1. */
#define ASM_VALENCE_BINS 16

/** Mesh quality against the optimal edge lengths of the params' alpha
 *  (ALPHA, MAX_LENGTH, GAP_COEFFICIENT and the callbacks, as for
 *  ASM_GEOMETRY_EDGE_LENGTH: the targets of the mesh's own fitted surface).
 *  Set struct_size = sizeof(asm_quality) before the call; as for
 *  asm_restructure_report, at most struct_size bytes are written. */
typedef struct asm_quality {
  size_t struct_size;
  int64_t vertices;
  int64_t triangles;
  double edge_ratio_mean; /**< mean over edges of l / l0 (A.5) */
  double edge_ratio_std;  /**< standard deviation of l / l0 (over all edges, divided by their number) */
  double edge_ratio_min;
  double edge_ratio_max;
  double min_angle_deg;   /**< smallest triangle angle */
  double max_angle_deg;   /**< largest triangle angle */
  double energy;          /**< mesh energy, eq. (1) */
  double target_nodes;    /**< integral of rho0 over the surface, eq. (14) */
  int64_t valence[ASM_VALENCE_BINS]; /**< coordination-number histogram */
} asm_quality;

/** Measures the mesh's quality (see asm_quality). Calls the length-scale
 *  callbacks once. Fails as asm_mesh_geometry for LENGTH_SCALE. */
ASM_API asm_status asm_mesh_quality(asm_quality *out, const asm_mesh *mesh,
                                    const asm_params *params);

/* ------------------------------------------------------------------------ */
/* Evolution: velocities and time steps (Sec. 2.3.2 and 4)                   */
/* ------------------------------------------------------------------------ */

/* Imposed linear flows u = G x, for asm_flow_gradient (strain rate 1). */
#define ASM_FLOW_NONE 0                /**< u = 0 (relaxation) */
#define ASM_FLOW_SHEAR 1               /**< u = y e_x */
#define ASM_FLOW_AXISYMMETRIC_STRAIN 2 /**< (u_r, u_z) = (-r/2, z) */
#define ASM_FLOW_PLANAR_EXTENSION 3    /**< u = (x, -y, 0) */

/** Writes the velocity gradient G (9 doubles, row-major: u_i = G_ij x_j) of a
 *  named flow (ASM_FLOW_*). */
ASM_API asm_status asm_flow_gradient(double *out, int32_t flow);

/** Opaque velocity source for asm_step: a host flow or drops in Stokes flow. */
typedef struct asm_velocity asm_velocity;

/**
 * Host velocity callback: writes the velocities (3 n, interleaved) at n
 * points xyz (3 n) at time t. Returns 0 on success; any other value (or a
 * non-finite velocity) aborts the call with ASM_E_CALLBACK, the mesh
 * unchanged. Called on the calling thread, once per stage of a step.
 */
typedef int (*asm_velocity_fn)(double *out_u, const double *xyz, size_t n,
                               double time, void *user_data);

/** Host linear flow u = u0 + G x (eq. 16): gradient 9 doubles row-major;
 *  u0 3 doubles or NULL (zero). Values are copied. */
ASM_API asm_status asm_velocity_create_linear(asm_velocity **out,
                                              const double *gradient,
                                              const double *u0);

/** Host velocity callback; user_data must outlive the source. */
ASM_API asm_status asm_velocity_create_callback(asm_velocity **out,
                                                asm_velocity_fn fn,
                                                void *user_data);

/**
 * Drops of viscosity ratio lambda (> 0) with constant tension in the imposed
 * flow Ca G x: node velocities from the boundary-integral equation (17) with
 * f = (kmin + kmax) n (18), over every surface of the mesh (Sec. 4.1).
 * Lengths in drop radii, time in mu a / sigma. lambda = 1 is explicit; other
 * lambda are solved iteratively (ASM_PARAM_BEM_TOLERANCE,
 * ASM_PARAM_BEM_MAX_ITERATIONS), warm-started from the previous step.
 * gradient may be NULL (no imposed flow).
 */
ASM_API asm_status asm_velocity_create_drops(asm_velocity **out,
                                             const double *gradient,
                                             double capillary_number,
                                             double viscosity_ratio);

/** Frees a velocity source; NULL is a no-op. */
ASM_API void asm_velocity_destroy(asm_velocity *velocity);

/** Simulation time of the mesh (0 after creation or reading; advanced by
 *  asm_step, copied by asm_mesh_clone). */
ASM_API asm_status asm_mesh_time(double *out, const asm_mesh *mesh);

/** Sets the simulation time (finite). */
ASM_API asm_status asm_mesh_set_time(asm_mesh *mesh, double time);

/**
 * Velocities (3 per vertex) of a source at the mesh's current nodes and
 * time, without moving them: for hosts that couple asmesh to their own
 * solvers. capacity counts vertices. ASM_PARAM_NORMAL_VELOCITY does not
 * apply: the full velocity is returned.
 */
ASM_API asm_status asm_mesh_velocities(double *out, size_t capacity,
                                       const asm_mesh *mesh,
                                       const asm_params *params,
                                       const asm_velocity *velocity);

/** Report of asm_step / asm_advance. Set struct_size = sizeof(asm_step_report). */
typedef struct asm_step_report {
  size_t struct_size;
  double time;              /**< mesh time after the call */
  double dt;                /**< the (last) step taken */
  int64_t steps;            /**< steps taken (1 for asm_step) */
  int64_t vertices;         /**< after restructuring */
  int64_t iterations;       /**< drop-solver iterations, summed over stages and steps */
  double residual;          /**< largest final relative residual of the solver */
  double max_speed;         /**< max |u| over the nodes in the (last) step */
  double volume;            /**< total enclosed volume after the call */
  int64_t nodes_added;      /**< by restructuring, summed */
  int64_t nodes_removed;
  int64_t flips;
  int32_t restructure_converged; /**< 0 if any restructuring hit its pass cap */
  int32_t reserved_;
  double seconds_velocity;  /**< wall-clock time in the velocity source */
  double seconds_restructure; /**< wall-clock time in asm_restructure */
} asm_step_report;

/**
 * Advances the mesh by one step of eq. (15), x' = u, with second-order
 * (Heun) time stepping, then restructures it (asm_restructure with the same
 * params and the mesh's callbacks) and advances its time. dt > 0 is the
 * step; dt = 0 picks dt = ASM_PARAM_TIME_STEP_FACTOR * l_min, the
 * capillary-stability criterion of Sec. 4.1.1 (l_min the shortest edge).
 * ASM_PARAM_NORMAL_VELOCITY = 1 moves nodes with the normal component only
 * (the shape evolves the same; node placement is the remesher's).
 *
 * Errors leave the mesh as it was: ASM_E_INVALID_ARGUMENT, ASM_E_CALLBACK
 * (a velocity or length callback failed or gave NaN/Inf), ASM_E_NOT_CONVERGED
 * (the drop solver did not reach its tolerance), ASM_E_INVALID_MESH (the step
 * would fold or invert the surface: take a smaller dt), ASM_E_LIMIT. A
 * restructuring that reaches its pass cap does not fail the step: the report
 * says restructure_converged = 0 and a warning is logged.
 */
ASM_API asm_status asm_step(asm_mesh *mesh, const asm_params *params,
                            const asm_velocity *velocity, double dt,
                            asm_step_report *report);

/**
 * Steps with dt = 0 (automatic) until the mesh time reaches t_end (the last
 * step shortened to land on it), at most max_steps steps (ASM_E_LIMIT
 * beyond, the mesh then valid at the time reached). On an error the mesh is
 * left after the last successful step and the report says how far it got.
 */
ASM_API asm_status asm_advance(asm_mesh *mesh, const asm_params *params,
                               const asm_velocity *velocity, double t_end,
                               int64_t max_steps, asm_step_report *report);

#ifdef __cplusplus
}
#endif

#endif /* ASMESH_ASMESH_H */
