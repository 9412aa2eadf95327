#include "xdmf.h"

#include <stdio.h>
#include <string.h>

#include "h5io.h"

static const char *base(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? s + 1 : path;
}

static void field(FILE *f, const char *file, const char *name, long k, long slices, int lx, int ly)
{
    fprintf(f,
            "      <Attribute Name=\"%s\" Center=\"Cell\">\n"
            "       <DataItem ItemType=\"HyperSlab\" Dimensions=\"%d %d\">\n"
            "        <DataItem Dimensions=\"3 3\" Format=\"XML\">%ld 0 0 1 1 1 1 %d %d</DataItem>\n"
            "        <DataItem Dimensions=\"%ld %d %d\" NumberType=\"Float\" Precision=\"4\" "
            "Format=\"HDF\">%s:/fields/%s</DataItem>\n"
            "       </DataItem>\n      </Attribute>\n",
            name, lx, ly, k, lx, ly, slices, lx, ly, file, name);
}

void xdmf_write(const mpc_scene *sc, const char *fields_file, long slices, int names)
{
    static const char *const NAMES[] = {"density",       "velocity_x",       "velocity_y",
                                        "density_inner", "velocity_x_inner", "velocity_y_inner"};
    char path[600], tmp[620];
    h5io_sibling(sc->output, ".xdmf", path, sizeof path);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (!f)
        return; /* the sidecar is a convenience; the data are in the HDF5 files */
    int lx = sc->cells_x, ly = sc->cells_y;
    long samples_per_slice = sc->fields_every / sc->sample_every;
    long total_samples = slices * samples_per_slice;
    fprintf(f, "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
               "  <Grid Name=\"mpcves\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (long k = 0; k < slices; k++) {
        double t = (double)(k + 1) * sc->fields_every * sc->dt;
        fprintf(f, "   <Grid Name=\"step %ld\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
                   "    <Time Value=\"%.10g\"/>\n    <Grid Name=\"fields\" GridType=\"Uniform\">\n"
                   "     <Topology TopologyType=\"2DCoRectMesh\" Dimensions=\"%d %d\"/>\n"
                   "     <Geometry GeometryType=\"ORIGIN_DXDY\">\n"
                   "      <DataItem Dimensions=\"2\" Format=\"XML\">0 0</DataItem>\n"
                   "      <DataItem Dimensions=\"2\" Format=\"XML\">1 1</DataItem>\n     </Geometry>\n",
                (k + 1) * sc->fields_every, t, lx + 1, ly + 1);
        for (int q = 0; q < names; q++)
            field(f, fields_file, NAMES[q], k, slices, lx, ly);
        fprintf(f, "    </Grid>\n");
        if (sc->has_vesicle) {
            long s = (k + 1) * samples_per_slice - 1;
            int nb = sc->beads;
            /* the membrane in the same swapped frame: XDMF X = our y, XDMF Y = our x */
            fprintf(f,
                    "    <Grid Name=\"membrane\" GridType=\"Uniform\">\n"
                    "     <Topology TopologyType=\"Polygon\" NumberOfElements=\"1\" "
                    "NodesPerElement=\"%d\"/>\n"
                    "     <Geometry GeometryType=\"XY\">\n"
                    "      <DataItem ItemType=\"Function\" Function=\"JOIN($0, $1)\" Dimensions=\"%d 2\">\n",
                    nb, nb);
            for (int c = 1; c >= 0; c--)
                fprintf(f,
                        "       <DataItem ItemType=\"HyperSlab\" Dimensions=\"%d 1\">\n"
                        "        <DataItem Dimensions=\"3 3\" Format=\"XML\">%ld 0 %d 1 1 1 1 %d 1</DataItem>\n"
                        "        <DataItem Dimensions=\"%ld %d 2\" NumberType=\"Float\" Precision=\"8\" "
                        "Format=\"HDF\">%s:/particles/membrane/position/value</DataItem>\n"
                        "       </DataItem>\n",
                        nb, s, c, nb, total_samples, nb, base(sc->output));
            fprintf(f, "      </DataItem>\n     </Geometry>\n    </Grid>\n");
        }
        fprintf(f, "   </Grid>\n");
    }
    fprintf(f, "  </Grid>\n </Domain>\n</Xdmf>\n");
    fclose(f);
    rename(tmp, path);
}
