"""MitralSPH client: the service's API (standard library only), result files (numpy, h5py)
and plots (matplotlib), the last two imported only when used."""
from .client import FINAL, Client, study_rows
from .errors import ApiError, JobTimeout, MitralSPHError, ServerUnreachable, StreamBroken
from .sse import Event

__all__ = ["Client", "ApiError", "MitralSPHError", "ServerUnreachable", "StreamBroken",
           "JobTimeout", "Event", "FINAL", "study_rows"]
__version__ = "0.1.0"
