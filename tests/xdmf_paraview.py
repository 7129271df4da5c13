"""make check-paraview (not part of make test: it needs Debian's paraview and python3-paraview):
ParaView's XDMF reader opens a run's run.xdmf, one time step per frame, each with the grains and
the tube (and the ball while it is there). Run with pvbatch: pvbatch tests/xdmf_paraview.py DIR."""
import sys

from paraview.simple import XDMFReader, servermanager

reader = XDMFReader(FileNames=[sys.argv[1] + '/run.xdmf'])
reader.UpdatePipelineInformation()
times = list(reader.TimestepValues)
status = 0 if len(times) == len(set(times)) and times == sorted(times) and times else 1
for t in times:
    reader.UpdatePipeline(t)
    data = servermanager.Fetch(reader)
    blocks, it = {}, data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        name = it.GetCurrentMetaData().Get(data.NAME()).split('[')[0]
        blocks[name] = (it.GetCurrentDataObject().GetNumberOfPoints(), it.GetCurrentDataObject().GetNumberOfCells())
        it.GoToNextItem()
    print(f'{t:+.6g} s: ' + ', '.join(f'{k} {v[0]} points {v[1]} cells' for k, v in blocks.items()))
    if 'grains' not in blocks or 'tube' not in blocks or blocks['grains'][0] == 0:
        status = 1
print('check-paraview: ok' if status == 0 else 'check-paraview: run.xdmf is not what ParaView should read',
      file=sys.stderr)
sys.exit(status)
