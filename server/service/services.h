// The gRPC services: each method hands its request to the handler of that RPC
// and converts the result. Streams are assembled and written here, so the
// handlers stay plain functions.
#ifndef HYSELAM_SERVER_SERVICE_SERVICES_H_
#define HYSELAM_SERVER_SERVICE_SERVICES_H_

#include "hyselam/v1/conversation_service.grpc.pb.h"
#include "hyselam/v1/localization_service.grpc.pb.h"
#include "hyselam/v1/map_service.grpc.pb.h"
#include "hyselam/v1/object_service.grpc.pb.h"
#include "hyselam/v1/place_service.grpc.pb.h"
#include "hyselam/v1/robot_service.grpc.pb.h"
#include "server/core/server_context.h"
#include "server/service/auth.h"

namespace hyselam::service {

using core::ServerContext;

class MapServiceImpl final : public v1::MapService::Service {
 public:
  MapServiceImpl(ServerContext* context, const Authorizer* authorizer)
      : context_(context), authorizer_(authorizer) {}

  grpc::Status CreateMap(grpc::ServerContext*, const v1::CreateMapRequest*,
                         v1::CreateMapResponse*) override;
  grpc::Status ListMaps(grpc::ServerContext*, const v1::ListMapsRequest*,
                        v1::ListMapsResponse*) override;
  grpc::Status GetMap(grpc::ServerContext*, const v1::GetMapRequest*,
                      v1::GetMapResponse*) override;
  grpc::Status DeleteMap(grpc::ServerContext*, const v1::DeleteMapRequest*,
                         v1::DeleteMapResponse*) override;
  grpc::Status UploadGridmap(
      grpc::ServerContext*,
      grpc::ServerReaderWriter<v1::UploadGridmapResponse, v1::UploadGridmapRequest>*)
      override;
  grpc::Status DownloadGridmap(grpc::ServerContext*, const v1::DownloadGridmapRequest*,
                               grpc::ServerWriter<v1::DownloadGridmapResponse>*) override;
  grpc::Status Watch(grpc::ServerContext*, const v1::WatchRequest*,
                     grpc::ServerWriter<v1::WatchResponse>*) override;
  grpc::Status GetTopology(grpc::ServerContext*, const v1::GetTopologyRequest*,
                           v1::GetTopologyResponse*) override;
  grpc::Status RenderMap(grpc::ServerContext*, const v1::RenderMapRequest*,
                         v1::RenderMapResponse*) override;

 private:
  ServerContext* const context_;
  const Authorizer* const authorizer_;
};

class PlaceServiceImpl final : public v1::PlaceService::Service {
 public:
  PlaceServiceImpl(ServerContext* context, const Authorizer* authorizer)
      : context_(context), authorizer_(authorizer) {}

  grpc::Status AddPlace(grpc::ServerContext*, const v1::AddPlaceRequest*,
                        v1::AddPlaceResponse*) override;
  grpc::Status GetPlace(grpc::ServerContext*, const v1::GetPlaceRequest*,
                        v1::GetPlaceResponse*) override;
  grpc::Status ListPlaces(grpc::ServerContext*, const v1::ListPlacesRequest*,
                          v1::ListPlacesResponse*) override;
  grpc::Status FindPlaces(grpc::ServerContext*, const v1::FindPlacesRequest*,
                          v1::FindPlacesResponse*) override;
  grpc::Status PlaceAt(grpc::ServerContext*, const v1::PlaceAtRequest*,
                       v1::PlaceAtResponse*) override;
  grpc::Status RenamePlace(grpc::ServerContext*, const v1::RenamePlaceRequest*,
                           v1::RenamePlaceResponse*) override;
  grpc::Status AddName(grpc::ServerContext*, const v1::AddNameRequest*,
                       v1::AddNameResponse*) override;
  grpc::Status RemoveName(grpc::ServerContext*, const v1::RemoveNameRequest*,
                          v1::RemoveNameResponse*) override;
  grpc::Status ConfirmName(grpc::ServerContext*, const v1::ConfirmNameRequest*,
                           v1::ConfirmNameResponse*) override;
  grpc::Status DeletePlace(grpc::ServerContext*, const v1::DeletePlaceRequest*,
                           v1::DeletePlaceResponse*) override;
  grpc::Status SplitPlace(grpc::ServerContext*, const v1::SplitPlaceRequest*,
                          v1::SplitPlaceResponse*) override;
  grpc::Status Connect(grpc::ServerContext*, const v1::ConnectRequest*,
                       v1::ConnectResponse*) override;
  grpc::Status Disconnect(grpc::ServerContext*, const v1::DisconnectRequest*,
                          v1::DisconnectResponse*) override;
  grpc::Status SetDoorState(grpc::ServerContext*, const v1::SetDoorStateRequest*,
                            v1::SetDoorStateResponse*) override;
  grpc::Status Neighbours(grpc::ServerContext*, const v1::NeighboursRequest*,
                          v1::NeighboursResponse*) override;
  grpc::Status Route(grpc::ServerContext*, const v1::RouteRequest*,
                     v1::RouteResponse*) override;
  grpc::Status ListUnnamed(grpc::ServerContext*, const v1::ListUnnamedRequest*,
                           v1::ListUnnamedResponse*) override;

 private:
  ServerContext* const context_;
  const Authorizer* const authorizer_;
};

class RobotServiceImpl final : public v1::RobotService::Service {
 public:
  RobotServiceImpl(ServerContext* context, const Authorizer* authorizer)
      : context_(context), authorizer_(authorizer) {}

  grpc::Status RegisterRobot(grpc::ServerContext*, const v1::RegisterRobotRequest*,
                             v1::RegisterRobotResponse*) override;
  grpc::Status GetRobot(grpc::ServerContext*, const v1::GetRobotRequest*,
                        v1::GetRobotResponse*) override;
  grpc::Status ListRobots(grpc::ServerContext*, const v1::ListRobotsRequest*,
                          v1::ListRobotsResponse*) override;
  grpc::Status ReportPose(grpc::ServerContext*, const v1::ReportPoseRequest*,
                          v1::ReportPoseResponse*) override;
  grpc::Status StreamPoses(grpc::ServerContext*, grpc::ServerReader<v1::ReportPoseRequest>*,
                           v1::StreamPosesResponse*) override;
  grpc::Status ListVisits(grpc::ServerContext*, const v1::ListVisitsRequest*,
                          v1::ListVisitsResponse*) override;
  grpc::Status WhereWas(grpc::ServerContext*, const v1::WhereWasRequest*,
                        v1::WhereWasResponse*) override;
  grpc::Status RobotsInPlace(grpc::ServerContext*, const v1::RobotsInPlaceRequest*,
                             v1::RobotsInPlaceResponse*) override;

 private:
  ServerContext* const context_;
  const Authorizer* const authorizer_;
};

class ConversationServiceImpl final : public v1::ConversationService::Service {
 public:
  ConversationServiceImpl(ServerContext* context, const Authorizer* authorizer)
      : context_(context), authorizer_(authorizer) {}

  grpc::Status Parse(grpc::ServerContext*, const v1::ParseRequest*,
                     v1::ParseResponse*) override;
  grpc::Status Converse(grpc::ServerContext*, const v1::ConverseRequest*,
                        v1::ConverseResponse*) override;
  grpc::Status UndoMerge(grpc::ServerContext*, const v1::UndoMergeRequest*,
                         v1::UndoMergeResponse*) override;
  grpc::Status ListDescriptions(grpc::ServerContext*, const v1::ListDescriptionsRequest*,
                                v1::ListDescriptionsResponse*) override;

 private:
  ServerContext* const context_;
  const Authorizer* const authorizer_;
};

class ObjectServiceImpl final : public v1::ObjectService::Service {
 public:
  ObjectServiceImpl(ServerContext* context, const Authorizer* authorizer)
      : context_(context), authorizer_(authorizer) {}

  grpc::Status AddObject(grpc::ServerContext*, const v1::AddObjectRequest*,
                         v1::AddObjectResponse*) override;
  grpc::Status GetObject(grpc::ServerContext*, const v1::GetObjectRequest*,
                         v1::GetObjectResponse*) override;
  grpc::Status ListObjects(grpc::ServerContext*, const v1::ListObjectsRequest*,
                           v1::ListObjectsResponse*) override;
  grpc::Status LocateObject(grpc::ServerContext*, const v1::LocateObjectRequest*,
                            v1::LocateObjectResponse*) override;
  grpc::Status ObjectsNear(grpc::ServerContext*, const v1::ObjectsNearRequest*,
                           v1::ObjectsNearResponse*) override;
  grpc::Status MoveObject(grpc::ServerContext*, const v1::MoveObjectRequest*,
                          v1::MoveObjectResponse*) override;
  grpc::Status RemoveObject(grpc::ServerContext*, const v1::RemoveObjectRequest*,
                            v1::RemoveObjectResponse*) override;
  grpc::Status ListDictionary(grpc::ServerContext*, const v1::ListDictionaryRequest*,
                              v1::ListDictionaryResponse*) override;
  grpc::Status PutDictionaryEntry(grpc::ServerContext*, const v1::PutDictionaryEntryRequest*,
                                  v1::PutDictionaryEntryResponse*) override;

 private:
  ServerContext* const context_;
  const Authorizer* const authorizer_;
};

class LocalizationServiceImpl final : public v1::LocalizationService::Service {
 public:
  LocalizationServiceImpl(ServerContext* context, const Authorizer* authorizer)
      : context_(context), authorizer_(authorizer) {}

  grpc::Status AddSignature(grpc::ServerContext*, const v1::AddSignatureRequest*,
                            v1::AddSignatureResponse*) override;
  grpc::Status Train(grpc::ServerContext*, const v1::TrainRequest*,
                     grpc::ServerWriter<v1::TrainResponse>*) override;
  grpc::Status Classify(grpc::ServerContext*, const v1::ClassifyRequest*,
                        v1::ClassifyResponse*) override;
  grpc::Status GetClassifier(grpc::ServerContext*, const v1::GetClassifierRequest*,
                             v1::GetClassifierResponse*) override;

 private:
  ServerContext* const context_;
  const Authorizer* const authorizer_;
};

}  // namespace hyselam::service

#endif  // HYSELAM_SERVER_SERVICE_SERVICES_H_
