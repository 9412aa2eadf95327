#include "xdmf.h"

#include <stdio.h>
#include <string.h>

#include "fields.h"
#include "h5io.h"


void xdmf_write(const mpc_scene *sc, const char *fields_file, long slices, int names)
{
    char path[600], tmp[620];
    h5io_sibling(sc->output, ".xdmf", path, sizeof path);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (!f)
        return; /* the sidecar is a convenience; the data are in the HDF5 files */
    const char *h5 = h5io_base_name(fields_file); /* the sidecar lies next to it */
    int lx = sc->cells_x, ly = sc->cells_y, nb = sc->beads;
    fprintf(f, "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
               "  <Grid Name=\"mpcves\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (long k = 0; k < slices; k++) {
        char frame[80];
        snprintf(frame, sizeof frame, "%s:/xdmf/frame_%06ld", h5, k);
        /* A structured mesh whose slowest index is x, as the fields are stored ([x][y]); its
         * points say where each corner lies (X = x, Y = y, z = 0). A 2DCoRectMesh would put the
         * slowest index on VTK's z. */
        fprintf(f, "   <Grid Name=\"step %ld\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
                   "    <Time Value=\"%.10g\"/>\n    <Grid Name=\"fields\" GridType=\"Uniform\">\n"
                   "     <Topology TopologyType=\"2DSMesh\" Dimensions=\"%d %d\"/>\n"
                   "     <Geometry GeometryType=\"XY\">\n"
                   "      <DataItem Dimensions=\"%d %d 2\" NumberType=\"Float\" Precision=\"8\" "
                   "Format=\"HDF\">%s:/xdmf/points</DataItem>\n     </Geometry>\n",
                (k + 1) * sc->fields_every, (double)(k + 1) * sc->fields_every * sc->derived.dt, lx + 1,
                ly + 1, lx + 1, ly + 1, h5);
        for (int q = 0; q < names; q++)
            fprintf(f,
                    "     <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
                    "      <DataItem Dimensions=\"%d %d\" NumberType=\"Float\" Precision=\"4\" "
                    "Format=\"HDF\">%s/%s</DataItem>\n     </Attribute>\n",
                    fields_name(q), lx, ly, frame, fields_name(q));
        fprintf(f, "    </Grid>\n");
        if (sc->has_vesicle)
            fprintf(f,
                    "    <Grid Name=\"membrane\" GridType=\"Uniform\">\n"
                    "     <Topology TopologyType=\"Polygon\" NumberOfElements=\"1\" "
                    "NodesPerElement=\"%d\">\n"
                    "      <DataItem Dimensions=\"1 %d\" NumberType=\"Int\" Format=\"HDF\">"
                    "%s:/xdmf/ring</DataItem>\n     </Topology>\n"
                    "     <Geometry GeometryType=\"XY\">\n"
                    "      <DataItem Dimensions=\"%d 2\" NumberType=\"Float\" Precision=\"8\" "
                    "Format=\"HDF\">%s/membrane</DataItem>\n     </Geometry>\n    </Grid>\n",
                    nb, nb, h5, nb, frame);
        fprintf(f, "   </Grid>\n");
    }
    fprintf(f, "  </Grid>\n </Domain>\n</Xdmf>\n");
    fclose(f);
    rename(tmp, path);
}
