"""The hand-written layer over the generated gRPC stubs."""

import dataclasses
import typing

import grpc

from hyselam.v1 import conversation_service_pb2 as conversation_pb2
from hyselam.v1 import conversation_service_pb2_grpc as conversation_grpc
from hyselam.v1 import map_service_pb2
from hyselam.v1 import map_service_pb2_grpc
from hyselam.v1 import object_service_pb2
from hyselam.v1 import object_service_pb2_grpc
from hyselam.v1 import place_service_pb2
from hyselam.v1 import place_service_pb2_grpc
from hyselam.v1 import robot_service_pb2
from hyselam.v1 import robot_service_pb2_grpc
from hyselam.v1 import semantic_map_pb2


class Error(Exception):
    """A failed call: `code` is the grpc.StatusCode, `details` the server's message."""

    def __init__(self, code: grpc.StatusCode, details: str, method: str = ""):
        super().__init__(f"{method + ': ' if method else ''}{code.name}: {details}")
        self.code = code
        self.details = details
        self.method = method


@dataclasses.dataclass
class Place:
    """A place: its id, main name (empty when unnamed), aliases and geometry."""
    id: str
    name: str
    aliases: typing.List[str]
    kind: str
    area: float
    center: typing.Tuple[float, float]
    message: semantic_map_pb2.Place = dataclasses.field(repr=False)

    @staticmethod
    def of(message: semantic_map_pb2.Place) -> "Place":
        name, aliases = "", []
        for word in message.words:
            if word.role == semantic_map_pb2.WORD_ROLE_NAME and not name:
                name = word.text
            elif word.role == semantic_map_pb2.WORD_ROLE_ALIAS:
                aliases.append(word.text)
        return Place(message.id, name, aliases,
                     semantic_map_pb2.PlaceKind.Name(message.kind), message.area,
                     (message.center.x, message.center.y), message)


@dataclasses.dataclass
class Route:
    """The places from start to end, the length in metres, and the way in words."""
    places: typing.List[Place]
    length: float
    instructions: str


@dataclasses.dataclass
class Location:
    """Where an object is: the sentence ("on the table in the kitchen"), its place."""
    object: str
    sentence: str
    place: typing.Optional[Place]


@dataclasses.dataclass
class Reply:
    """What the server said back to a message, and the questions it asks."""
    text: str
    questions: typing.List[str]
    map_version: int
    message: conversation_pb2.ConverseResponse = dataclasses.field(repr=False)


class _Auth(grpc.AuthMetadataPlugin):
    def __init__(self, token: str):
        self._metadata = (("authorization", "Bearer " + token),)

    def __call__(self, context, callback):
        callback(self._metadata, None)


class Client:
    """A connection to hyselamd.

    Client(address, token=None, root_cert=None, timeout=30): `root_cert` (PEM
    bytes or a file path) turns on TLS; `token` is sent with every call.
    Every call raises `Error` (with the gRPC code) when it fails.
    """

    def __init__(self, address: str = "127.0.0.1:50051", token: typing.Optional[str] = None,
                 root_cert: typing.Union[bytes, str, None] = None, timeout: float = 30.0):
        self.timeout = timeout
        self._metadata = ()
        if root_cert is not None:
            if isinstance(root_cert, str):
                with open(root_cert, "rb") as f:
                    root_cert = f.read()
            credentials = grpc.ssl_channel_credentials(root_certificates=root_cert)
            if token:
                credentials = grpc.composite_channel_credentials(
                    credentials, grpc.metadata_call_credentials(_Auth(token)))
            self._channel = grpc.secure_channel(address, credentials)
        else:
            # Call credentials need TLS; on a plaintext channel the token
            # goes as metadata of each call.
            self._channel = grpc.insecure_channel(address)
            if token:
                self._metadata = (("authorization", "Bearer " + token),)
        self._maps = map_service_pb2_grpc.MapServiceStub(self._channel)
        self._places = place_service_pb2_grpc.PlaceServiceStub(self._channel)
        self._robots = robot_service_pb2_grpc.RobotServiceStub(self._channel)
        self._objects = object_service_pb2_grpc.ObjectServiceStub(self._channel)
        self._conversation = conversation_grpc.ConversationServiceStub(self._channel)

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        self._channel.close()

    def stub(self, service: str):
        """The generated stub of `service` ("MapService", "PlaceService", ...)."""
        return {"MapService": self._maps, "PlaceService": self._places,
                "RobotService": self._robots, "ObjectService": self._objects,
                "ConversationService": self._conversation}[service]

    def _call(self, method, request, name: str):
        try:
            return method(request, timeout=self.timeout, metadata=self._metadata)
        except grpc.RpcError as e:
            raise Error(e.code(), e.details(), name) from None

    # --- maps ------------------------------------------------------------

    def maps(self) -> typing.List[str]:
        """The names of the maps."""
        response = self._call(self._maps.ListMaps, map_service_pb2.ListMapsRequest(), "ListMaps")
        return [m.name for m in response.maps]

    def create_map(self, name: str, description: str = "") -> str:
        """Creates an empty map; returns its id."""
        response = self._call(self._maps.CreateMap,
                              map_service_pb2.CreateMapRequest(name=name, description=description),
                              "CreateMap")
        return response.map.id

    def delete_map(self, map: str) -> None:
        self._call(self._maps.DeleteMap, map_service_pb2.DeleteMapRequest(map=map), "DeleteMap")

    # --- places ----------------------------------------------------------

    def add_place(self, map: str, name: str,
                  polygon: typing.Sequence[typing.Tuple[float, float]]) -> Place:
        """Adds a place by hand (a polygon in metres)."""
        request = place_service_pb2.AddPlaceRequest(map=map, name=name)
        for x, y in polygon:
            point = request.polygon.points.add()
            point.x, point.y = x, y
        return Place.of(self._call(self._places.AddPlace, request, "AddPlace").place)

    def connect(self, map: str, a: str, b: str, door: typing.Tuple[float, float],
                width: float = 0.9) -> None:
        """Connects places `a` and `b` through a door at `door` (metres)."""
        request = place_service_pb2.ConnectRequest(map=map, place_a=a, place_b=b, width=width)
        request.door.x, request.door.y = door
        self._call(self._places.Connect, request, "Connect")

    def place_at(self, map: str, x: float, y: float) -> Place:
        """The place at (x, y); raises Error(NOT_FOUND) when there is none."""
        response = self._call(self._places.PlaceAt,
                              place_service_pb2.PlaceAtRequest(map=map, x=x, y=y), "PlaceAt")
        return Place.of(response.place)

    def places(self, map: str) -> typing.List[Place]:
        response = self._call(self._places.ListPlaces,
                              place_service_pb2.ListPlacesRequest(map=map), "ListPlaces")
        return [Place.of(p) for p in response.places]

    def unnamed(self, map: str) -> typing.List[Place]:
        """The places nobody has named yet."""
        response = self._call(self._places.ListUnnamed,
                              place_service_pb2.ListUnnamedRequest(map=map), "ListUnnamed")
        return [Place.of(p) for p in response.places]

    def route(self, map: str, start: str, end: str) -> Route:
        """The way from place `start` to place `end` (names, aliases or ids)."""
        request = place_service_pb2.RouteRequest(map=map, to=end)
        setattr(request, "from", start)
        response = self._call(self._places.Route, request, "Route")
        return Route([Place.of(step.place) for step in response.steps], response.length,
                     response.instructions)

    # --- objects ---------------------------------------------------------

    def where_is(self, map: str, what: str) -> typing.List[Location]:
        """Where the object (or kind of object) `what` is, nearest facts first."""
        response = self._call(self._objects.LocateObject,
                              object_service_pb2.LocateObjectRequest(map=map, object=what),
                              "LocateObject")
        locations = []
        for location in response.locations:
            place = Place.of(location.place) if location.HasField("place") else None
            locations.append(Location(location.object.name, location.sentence, place))
        return locations

    # --- robots ----------------------------------------------------------

    def report_pose(self, map: str, robot: str, x: float, y: float, yaw: float = 0.0,
                    register: bool = True):
        """Reports where `robot` is; returns the server's RobotPose."""
        request = robot_service_pb2.ReportPoseRequest(map=map, robot=robot,
                                                      register_if_missing=register)
        request.pose.x, request.pose.y, request.pose.yaw = x, y, yaw
        return self._call(self._robots.ReportPose, request, "ReportPose")

    # --- conversation ----------------------------------------------------

    def tell(self, map: str, text: str, robot: str = "", user: str = "") -> Reply:
        """Says `text` to the map (as `user`, to `robot`), as `hyselam tell` does."""
        response = self._call(self._conversation.Converse,
                              conversation_pb2.ConverseRequest(map=map, text=text, robot=robot,
                                                               user=user),
                              "Converse")
        return Reply(response.reply, [q.text for q in response.questions], response.map_version,
                     response)

    ask = tell

    # --- the change stream -----------------------------------------------

    def watch(self, map: str, from_version: int = 0, include_poses: bool = False):
        """Yields the map's changes as WatchResponse messages (a snapshot or the
        missed deltas first, then each change as it happens). Stop iterating or
        call close() to end it; raises Error when the stream fails."""
        request = map_service_pb2.WatchRequest(map=map, from_version=from_version,
                                               include_poses=include_poses)
        stream = self._maps.Watch(request, metadata=self._metadata)
        try:
            for event in stream:
                yield event
        except grpc.RpcError as e:
            if e.code() != grpc.StatusCode.CANCELLED:
                raise Error(e.code(), e.details(), "Watch") from None
        finally:
            stream.cancel()
